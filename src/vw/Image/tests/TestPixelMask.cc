// Tests of <vw/Image/PixelMask.h>: layout, access, validity propagation through arithmetic,
// math and casts, and the functions of table 4.10.
#include <vw/Image/PixelTypes.h>

#include <gtest/gtest.h>

#include <sstream>
#include <type_traits>

namespace {
using namespace vw;

using MaskRGB = PixelMask<PixelRGB<float>>;

static_assert(sizeof(PixelMask<PixelRGB<uint8>>) == 4);
static_assert(sizeof(PixelMask<float>) == 8);
static_assert(std::is_trivially_copyable_v<MaskRGB> && std::is_standard_layout_v<MaskRGB>);
static_assert(std::is_same_v<PixelChannelType_t<MaskRGB>, float>);
static_assert(PixelNumChannels_v<MaskRGB> == 4);
static_assert(PixelNumChannels_v<PixelMask<float>> == 2);
static_assert(std::is_same_v<PixelChannelCast_t<MaskRGB, uint8>, PixelMask<PixelRGB<uint8>>>);
static_assert(IsCompound_v<PixelMask<float>>);
static_assert(IsMasked_v<MaskRGB> && !IsMasked_v<PixelRGB<float>>);
static_assert(std::is_same_v<UnmaskedPixelType_t<MaskRGB>, PixelRGB<float>>);
static_assert(
    std::is_same_v<PixelMakeComplex_t<MaskRGB>, PixelMask<PixelRGB<std::complex<float>>>>);

TEST(PixelMask, ConstructionAndAccess) {
  MaskRGB invalid;
  EXPECT_FALSE(invalid.valid());
  EXPECT_EQ(invalid.child(), PixelRGB<float>(0, 0, 0));
  MaskRGB m(PixelRGB<float>(1, 2, 3));
  EXPECT_TRUE(m.valid());
  EXPECT_EQ(m[0], 1);
  EXPECT_EQ(m(2), 3);
  EXPECT_EQ(m[3], 1.0f);  // the validity channel: ChannelRange max
  m[1] = 5;
  EXPECT_EQ(m.child().g(), 5);
  PixelMask<PixelRGB<uint8>> from_channels(1, 2, 3);
  EXPECT_TRUE(from_channels.valid());
  EXPECT_EQ(from_channels[3], 255);
  PixelMask<float> scalar = 2.5f;  // implicit from the child
  EXPECT_EQ(scalar[0], 2.5f);
  EXPECT_EQ(scalar.child(), 2.5f);
  PixelMask<PixelGray<float>> gray = 0.5f;  // through the child's implicit constructor
  EXPECT_EQ(gray.child().v(), 0.5f);
  m.invalidate();
  EXPECT_FALSE(m.valid());
  EXPECT_EQ(m[3], 0.0f);
  m.toggle();
  EXPECT_TRUE(m.valid());
  m.validate();
  EXPECT_TRUE(m.valid());
  std::ostringstream os;
  os << PixelMask<PixelRGB<uint8>>(1, 2, 3) << PixelMask<uint8>();
  EXPECT_EQ(os.str(), "PixelMask(PixelRGB(1,2,3),valid)PixelMask(0,invalid)");
}

TEST(PixelMask, Conversions) {
  // Another child type: explicit, validity carries over (stored in the new channel type).
  auto invalid = MaskRGB::with_validity(PixelRGB<float>(1, 2, 3), false);
  PixelMask<PixelRGB<uint8>> m8(invalid);
  EXPECT_FALSE(m8.valid());
  EXPECT_EQ(m8.child(), PixelRGB<uint8>(1, 2, 3));
  static_assert(!std::is_convertible_v<MaskRGB, PixelMask<PixelRGB<uint8>>>);
  // Another family, same channel type: implicit like the child.
  PixelMask<PixelGray<float>> g = MaskRGB(PixelRGB<float>(1, 0, 0));
  EXPECT_TRUE(g.valid());
  EXPECT_FLOAT_EQ(g.child().v(), 0.299f);
  auto c = pixel_channel_cast<uint8>(MaskRGB(PixelRGB<float>(1, 2, 3)));
  static_assert(std::is_same_v<decltype(c), PixelMask<PixelRGB<uint8>>>);
  EXPECT_TRUE(c.valid());
  EXPECT_EQ(c[3], 255);
  auto r = pixel_channel_cast_rescale<uint8>(MaskRGB(PixelRGB<float>(1, 0, 0.5f)));
  EXPECT_EQ(r, (PixelMask<PixelRGB<uint8>>(255, 0, 128)));
  auto gi = pixel_cast<PixelMask<PixelGray<float>>>(invalid);
  EXPECT_FALSE(gi.valid());
  EXPECT_EQ(pixel_cast<PixelRGB<float>>(invalid), PixelRGB<float>(1, 2, 3));  // drops the mask
  EXPECT_TRUE(pixel_cast<PixelMask<float>>(2.0f).valid());
}

TEST(PixelMask, ArithmeticPropagatesValidity) {
  MaskRGB a(PixelRGB<float>(1, 2, 3)), b(PixelRGB<float>(1, 1, 1));
  auto invalid = MaskRGB::with_validity(PixelRGB<float>(4, 5, 6), false);
  auto s = a + b;
  static_assert(std::is_same_v<decltype(s), MaskRGB>);
  EXPECT_TRUE(s.valid());
  EXPECT_EQ(s.child(), PixelRGB<float>(2, 3, 4));
  EXPECT_FALSE((a + invalid).valid());
  EXPECT_FALSE((invalid * a).valid());
  EXPECT_EQ((a - invalid).child(), PixelRGB<float>(-3, -3, -3));  // data is still computed
  // With unmasked pixels and scalars: valid iff the mask is.
  auto p = a * PixelRGB<uint8>(2, 2, 2);
  static_assert(std::is_same_v<decltype(p), MaskRGB>);
  EXPECT_TRUE(p.valid());
  EXPECT_EQ(p.child(), PixelRGB<float>(2, 4, 6));
  EXPECT_FALSE((PixelRGB<float>(1, 1, 1) + invalid).valid());
  EXPECT_FALSE((2.0f * invalid).valid());
  auto d = PixelMask<PixelRGB<uint8>>(1, 2, 3) / 2.0;
  static_assert(std::is_same_v<decltype(d), PixelMask<PixelRGB<double>>>);
  EXPECT_EQ(d.child(), PixelRGB<double>(0.5, 1, 1.5));
  EXPECT_EQ(d[3], 1.0);
  auto n = -invalid;
  EXPECT_FALSE(n.valid());
  EXPECT_EQ(n.child(), PixelRGB<float>(-4, -5, -6));
  // Masked scalars.
  PixelMask<float> ms = 2.0f;
  EXPECT_EQ((ms * 3).child(), 6.0f);
  EXPECT_EQ((ms + PixelMask<float>()).valid(), false);
  EXPECT_EQ((PixelRGB<float>(1, 2, 3) * ms).child(), PixelRGB<float>(2, 4, 6));
}

template <class A, class B>
concept AddAssignable = requires(A& a, B b) { a += b; };

TEST(PixelMask, CompoundAssignment) {
  MaskRGB a(PixelRGB<float>(1, 2, 3));
  a += PixelRGB<float>(1, 1, 1);
  EXPECT_TRUE(a.valid());
  EXPECT_EQ(a.child(), PixelRGB<float>(2, 3, 4));
  a *= 2;
  EXPECT_EQ(a.child(), PixelRGB<float>(4, 6, 8));
  a -= MaskRGB();
  EXPECT_FALSE(a.valid());
  EXPECT_EQ(a.child(), PixelRGB<float>(4, 6, 8));
  // An unmasked pixel cannot hold the validity.
  static_assert(!AddAssignable<PixelRGB<float>, MaskRGB>);
  static_assert(AddAssignable<MaskRGB, PixelRGB<float>>);
}

TEST(PixelMask, EqualityComparesValidity) {
  MaskRGB a(PixelRGB<float>(1, 2, 3));
  EXPECT_EQ(a, MaskRGB(PixelRGB<float>(1, 2, 3)));
  EXPECT_NE(a, MaskRGB::with_validity(PixelRGB<float>(1, 2, 3), false));
  EXPECT_EQ(a, (PixelMask<PixelRGB<uint8>>(1, 2, 3)));  // validity 1.0 vs 255: both valid
}

TEST(PixelMask, MathFunctions) {
  auto r = sqrt(MaskRGB(PixelRGB<float>(1, 4, 9)));
  static_assert(std::is_same_v<decltype(r), MaskRGB>);
  EXPECT_TRUE(r.valid());
  EXPECT_EQ(r.child(), PixelRGB<float>(1, 2, 3));
  auto invalid = MaskRGB::with_validity(PixelRGB<float>(1, 4, 9), false);
  EXPECT_FALSE(sqrt(invalid).valid());
  EXPECT_FALSE(pow(MaskRGB(PixelRGB<float>(1, 2, 3)), invalid).valid());
  EXPECT_EQ(pow(MaskRGB(PixelRGB<float>(1, 2, 3)), 2.0f).child(), PixelRGB<float>(1, 4, 9));
  EXPECT_EQ(max(invalid, PixelRGB<float>(5, 5, 5)).child(), PixelRGB<float>(5, 5, 9));
}

TEST(PixelMask, Table410Functions) {
  MaskRGB valid(PixelRGB<float>(1, 2, 3));
  auto invalid = MaskRGB::with_validity(PixelRGB<float>(1, 2, 3), false);
  EXPECT_FALSE(is_transparent(valid));
  EXPECT_TRUE(is_transparent(invalid));
  EXPECT_TRUE(is_valid(valid));
  EXPECT_FALSE(is_valid(invalid));
  // Non-masked pixels are always valid; alpha pixels are transparent at alpha 0.
  EXPECT_TRUE(is_valid(PixelRGBA<uint8>(0, 0, 0, 0)));
  EXPECT_TRUE(is_transparent(PixelRGBA<uint8>(0, 0, 0, 0)));
  EXPECT_FALSE(is_transparent(PixelRGBA<uint8>(0, 0, 0, 1)));
  EXPECT_TRUE(is_transparent(PixelGrayA<float>(0.5f, 0)));
  EXPECT_FALSE(is_transparent(PixelRGB<uint8>(0, 0, 0)));
  EXPECT_FALSE(is_transparent(0.0f));
  EXPECT_TRUE(is_valid(3));

  validate(invalid);
  EXPECT_TRUE(invalid.valid());
  invalidate(invalid);
  EXPECT_FALSE(invalid.valid());
  toggle(invalid);
  EXPECT_TRUE(invalid.valid());
  toggle(invalid);
  EXPECT_FALSE(invalid.valid());
  PixelRGB<float> plain(1, 2, 3);
  validate(plain);
  invalidate(plain);
  toggle(plain);
  EXPECT_EQ(plain, PixelRGB<float>(1, 2, 3));  // no-ops

  auto child = remove_mask(valid);
  static_assert(std::is_same_v<decltype(child), PixelRGB<float>>);
  EXPECT_EQ(child, PixelRGB<float>(1, 2, 3));
  EXPECT_EQ(remove_mask(plain), plain);
  EXPECT_EQ(remove_mask(2.5), 2.5);
}

} // namespace
