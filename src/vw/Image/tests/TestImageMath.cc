// Tests of <vw/Image/ImageMath.h>: the operators of table 4.3, the functions of table 4.4,
// result pixel types, division by zero, masks, in-place compound assignment, laziness.
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/PixelTypes.h>

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numeric>
#include <string>
#include <type_traits>

namespace {
using namespace vw;

ImageView<float> ramp(int32 cols, int32 rows, float start = 0, float step = 1) {
  ImageView<float> im(cols, rows);
  for (int32 y = 0; y < rows; ++y)
    for (int32 x = 0; x < cols; ++x) im(x, y) = start + step * float(y * cols + x);
  return im;
}

template <class V> using pix = typename std::remove_cvref_t<V>::pixel_type;

// ---- Compile-time properties ----------------------------------------------------------

template <class A, class B> concept Multipliable = requires(A a, B b) { a * b; };
template <class A, class B> concept Addable = requires(A a, B b) { a + b; };
template <class A, class B> concept PlusAssignable = requires(A a, B b) { a += b; };

static_assert(!Multipliable<ImageView<float>, std::string>, "no hijacking of non-pixels");
static_assert(!Addable<std::string, ImageView<float>>);
static_assert(!Addable<int, std::string>);
static_assert(!PlusAssignable<ImageView<float>, std::string>);
static_assert(Multipliable<ImageView<float>, float>);
static_assert(Multipliable<double, ImageView<PixelRGB<uint8>>>);
// gray * RGB is rejected at the pixel level the views are built on (and the image
// operator stops with a static_assert: see tests/compile_fail/GrayImageTimesRGBImage.cc).
static_assert(!std::is_invocable_v<detail::ProductFunc const&, PixelGray<float>, PixelRGB<float>>);
static_assert(std::is_invocable_v<detail::ProductFunc const&, PixelRGB<float>, PixelRGB<float>>);
static_assert(std::is_invocable_v<detail::ProductFunc const&, PixelRGB<float>, float>);

TEST(ImageMath, ResultPixelTypesFollowCpp) {
  ImageView<float> f(2, 2);
  ImageView<double> d(2, 2);
  ImageView<uint8> u(2, 2);
  ImageView<PixelRGB<float>> rgb(2, 2);
  ImageView<PixelRGB<uint8>> rgb8(2, 2);
  static_assert(std::is_same_v<pix<decltype(f + f)>, float>);
  static_assert(std::is_same_v<pix<decltype(f * 2.0f)>, float>);
  static_assert(std::is_same_v<pix<decltype(0.1f * (f - f))>, float>);
  static_assert(std::is_same_v<pix<decltype(f * 2.0)>, double>);
  static_assert(std::is_same_v<pix<decltype(f + d)>, double>);
  static_assert(std::is_same_v<pix<decltype(u + u)>, int>);
  // Section 5.2: a compound pixel type operating with itself returns itself.
  static_assert(std::is_same_v<pix<decltype(rgb8 + rgb8)>, PixelRGB<uint8>>);
  static_assert(std::is_same_v<pix<decltype(rgb8 / rgb8)>, PixelRGB<uint8>>);
  static_assert(std::is_same_v<pix<decltype(rgb8 * 2)>, PixelRGB<int>>);
  static_assert(std::is_same_v<pix<decltype(rgb8 + rgb)>, PixelRGB<float>>);
  static_assert(std::is_same_v<pix<decltype(rgb * 2.0f)>, PixelRGB<float>>);
  static_assert(std::is_same_v<pix<decltype(2.0 * rgb)>, PixelRGB<double>>);
  static_assert(std::is_same_v<pix<decltype(rgb * f)>, PixelRGB<float>>);
  static_assert(std::is_same_v<pix<decltype(-rgb8)>, PixelRGB<int>>);
  static_assert(std::is_same_v<pix<decltype(sin(f))>, float>);
  static_assert(std::is_same_v<pix<decltype(sin(d))>, double>);
  static_assert(std::is_same_v<pix<decltype(sin(u))>, double>);
  static_assert(std::is_same_v<pix<decltype(pow(f, 1.8f))>, float>);
  static_assert(std::is_same_v<pix<decltype(pow(f, 1.8))>, double>);
  static_assert(std::is_same_v<pix<decltype(abs(u))>, uint8>);
  static_assert(std::is_same_v<pix<decltype(min(f, f))>, float>);
  static_assert(std::is_same_v<pix<decltype(max(u, 3))>, int>);
  static_assert(std::is_same_v<pix<decltype(sqrt(rgb))>, PixelRGB<float>>);
  static_assert(std::is_same_v<pix<decltype(abs(f - f) * 0.5f + min(f, f) * f)>, float>);
}

// ---- Operators --------------------------------------------------------------------------

TEST(ImageMath, ImageOpImage) {
  ImageView<float> a = ramp(5, 3, 1), b = ramp(5, 3, 2, 0.5f);
  ImageView<float> s = a + b, d = a - b, p = a * b, q = a / b;
  for (int32 y = 0; y < 3; ++y)
    for (int32 x = 0; x < 5; ++x) {
      EXPECT_FLOAT_EQ(s(x, y), a(x, y) + b(x, y));
      EXPECT_FLOAT_EQ(d(x, y), a(x, y) - b(x, y));
      EXPECT_FLOAT_EQ(p(x, y), a(x, y) * b(x, y));
      EXPECT_FLOAT_EQ(q(x, y), a(x, y) / b(x, y));
    }
  ImageView<float> wrong(4, 3);
  EXPECT_THROW(a + wrong, ArgumentErr);
}

TEST(ImageMath, ImageOpScalarAndScalarOpImage) {
  ImageView<float> a = ramp(4, 2, 1);
  ImageView<float> r;
  r = a + 2.0f;
  EXPECT_FLOAT_EQ(r(3, 1), 8 + 2);
  r = 2.0f - a;
  EXPECT_FLOAT_EQ(r(3, 1), 2 - 8);
  r = a * 3;
  EXPECT_FLOAT_EQ(r(1, 0), 6);
  r = 3.0 * a;
  EXPECT_FLOAT_EQ(r(1, 0), 6);
  r = a / 4.0f;
  EXPECT_FLOAT_EQ(r(1, 1), 6.0f / 4);
  r = 12.0f / a;
  EXPECT_FLOAT_EQ(r(2, 0), 4);
  r = -a;
  EXPECT_FLOAT_EQ(r(2, 1), -7);
}

TEST(ImageMath, PerChannelOnColorPixels) {
  ImageView<PixelRGB<float>> a(3, 2), b(3, 2);
  a(1, 1) = PixelRGB<float>(1, 2, 3);
  b(1, 1) = PixelRGB<float>(4, 5, 6);
  ImageView<PixelRGB<float>> r = a * b;
  EXPECT_EQ(r(1, 1), PixelRGB<float>(4, 10, 18));
  r = a * 2.0f + b;
  EXPECT_EQ(r(1, 1), PixelRGB<float>(6, 9, 12));
  r = a + PixelRGB<float>(1, 1, 2);  // a pixel is a constant image
  EXPECT_EQ(r(1, 1), PixelRGB<float>(2, 3, 5));
  EXPECT_EQ(r(0, 0), PixelRGB<float>(1, 1, 2));
  ImageView<float> scale(3, 2);
  scale(1, 1) = 10;
  r = a * scale;  // an image of scalars scales every channel
  EXPECT_EQ(r(1, 1), PixelRGB<float>(10, 20, 30));
  ImageView<PixelRGB<uint8>> c(1, 1);
  c(0, 0) = PixelRGB<uint8>(200, 100, 50);
  ImageView<PixelRGB<uint8>> sum = c + c;  // uint8 kept, saturating
  EXPECT_EQ(sum(0, 0), PixelRGB<uint8>(255, 200, 100));
  ImageView<PixelRGB<uint8>> diff = c - (c + c);
  EXPECT_EQ(diff(0, 0), PixelRGB<uint8>(0, 0, 0));
  // Widening one operand first keeps every value (the promoted form).
  ImageView<PixelRGB<int>> wide = channel_cast<int>(c) + c;
  EXPECT_EQ(wide(0, 0), PixelRGB<int>(400, 200, 100));
  // The mean of two uint8 images, without clipping: widen, add, divide, narrow.
  ImageView<PixelRGB<uint8>> d(1, 1);
  d(0, 0) = PixelRGB<uint8>(100, 250, 0);
  ImageView<PixelRGB<uint8>> mean = channel_cast<uint8>((channel_cast<int>(c) + d) / 2);
  EXPECT_EQ(mean(0, 0), PixelRGB<uint8>(150, 175, 25));
  // Division by zero stays zero, in the kept type.
  ImageView<PixelRGB<uint8>> q = c / d;
  EXPECT_EQ(q(0, 0), PixelRGB<uint8>(2, 0, 0));
}

TEST(ImageMath, DivisionByZeroGivesZero) {
  ImageView<float> a = ramp(3, 1, 1), z(3, 1);
  z(1, 0) = 2;
  ImageView<float> r = a / z;
  EXPECT_EQ(r(0, 0), 0);
  EXPECT_FLOAT_EQ(r(1, 0), 1);
  EXPECT_EQ(r(2, 0), 0);
  r = a / 0.0f;
  for (float v : r) EXPECT_EQ(v, 0);
  r = 5.0f / z;
  EXPECT_EQ(r(0, 0), 0);
  EXPECT_FLOAT_EQ(r(1, 0), 2.5f);
  ImageView<int> i(2, 1), iz(2, 1);
  i(0, 0) = 7, i(1, 0) = 9, iz(1, 0) = 3;
  ImageView<int> ir = i / iz;  // integer division by zero must not trap
  EXPECT_EQ(ir(0, 0), 0);
  EXPECT_EQ(ir(1, 0), 3);
  ir = i / 0;
  EXPECT_EQ(ir(1, 0), 0);
  ir = 12 / iz;
  EXPECT_EQ(ir(0, 0), 0);
  EXPECT_EQ(ir(1, 0), 4);
  // Per channel.
  ImageView<PixelRGB<float>> c(1, 1), cz(1, 1);
  c(0, 0) = PixelRGB<float>(1, 2, 3);
  cz(0, 0) = PixelRGB<float>(0, 4, 0);
  ImageView<PixelRGB<float>> cr = c / cz;
  EXPECT_EQ(cr(0, 0), PixelRGB<float>(0, 0.5f, 0));
  cr = 8.0f / cz;
  EXPECT_EQ(cr(0, 0), PixelRGB<float>(0, 2, 0));
  cr = c / PixelRGB<float>(2, 0, 1);
  EXPECT_EQ(cr(0, 0), PixelRGB<float>(0.5f, 0, 3));
}

TEST(ImageMath, CompoundAssignmentInPlace) {
  ImageView<float> bg = ramp(64, 40), src = ramp(64, 40, 100, 2);
  ImageView<float> expect(64, 40);
  for (int32 y = 0; y < 40; ++y)
    for (int32 x = 0; x < 64; ++x) expect(x, y) = bg(x, y) + 0.1f * (src(x, y) - bg(x, y));
  float* memory = bg.data();
  bg += 0.1f * (src - bg);
  EXPECT_EQ(bg.data(), memory) << "in place";
  for (int32 y = 0; y < 40; ++y)
    for (int32 x = 0; x < 64; ++x) EXPECT_FLOAT_EQ(bg(x, y), expect(x, y));
  ImageView<float> a = ramp(3, 2);
  a *= 2;
  EXPECT_EQ(a(2, 1), 10);
  a -= 1.0f;
  EXPECT_EQ(a(2, 1), 9);
  a /= 0;
  EXPECT_EQ(a(2, 1), 0);
  a += src.cols() == 64 ? ramp(3, 2) : ramp(3, 2);
  EXPECT_EQ(a(2, 1), 5);
  ImageView<uint8> u(2, 1);
  u(0, 0) = 100;
  u += 27;  // computed in int, stored back as uint8
  EXPECT_EQ(u(0, 0), 127);
  ImageView<float> wrong(2, 2);
  EXPECT_THROW(a += wrong, ArgumentErr);
}

TEST(ImageMath, CompoundAssignmentOnStridedView) {
  ImageView<float> big(6, 4);
  StridedView<float> window(big.buffer(), &big(2, 1), 3, 2, 1, 1, big.rstride(), big.pstride());
  window += 5.0f;
  EXPECT_EQ(big(2, 1), 5);
  EXPECT_EQ(big(4, 2), 5);
  EXPECT_EQ(big(1, 1), 0);
  EXPECT_EQ(big(5, 2), 0);
  ImageView<float> other(3, 2);
  other(0, 0) = 2;
  StridedView<float>(window) *= other;
  EXPECT_EQ(big(2, 1), 10);
  EXPECT_EQ(big(3, 1), 0);
}

TEST(ImageMath, IIRBackgroundByAssignment) {
  ImageView<float> bg = ramp(16, 8), input = ramp(16, 8, 10);
  double const alpha = 0.25;
  ImageView<float> expect(16, 8);
  for (int32 y = 0; y < 8; ++y)
    for (int32 x = 0; x < 16; ++x)
      expect(x, y) = float(alpha * input(x, y) + (1 - alpha) * bg(x, y));
  bg = alpha * input + (1 - alpha) * bg;
  for (int32 y = 0; y < 8; ++y)
    for (int32 x = 0; x < 16; ++x) EXPECT_FLOAT_EQ(bg(x, y), expect(x, y));
}

// ---- Functions --------------------------------------------------------------------------

TEST(ImageMath, UnaryFunctionsMatchStd) {
  ImageView<float> a = ramp(7, 3, 0.05f, 0.04f);  // in (0, 1): every function is defined
  ImageView<float> g = ramp(7, 3, 1.5f, 0.25f);   // >= 1 for acosh
  auto check = [&](auto const& view, auto f, ImageView<float> const& in, char const* name) {
    ImageView<float> out = view;
    for (int32 y = 0; y < in.rows(); ++y)
      for (int32 x = 0; x < in.cols(); ++x)
        EXPECT_FLOAT_EQ(out(x, y), f(in(x, y))) << name << " at " << x << "," << y;
  };
#define VW_CHECK1(fn, in) check(fn(in), [](float v) { return std::fn(v); }, in, #fn)
  VW_CHECK1(sin, a); VW_CHECK1(cos, a); VW_CHECK1(tan, a); VW_CHECK1(asin, a);
  VW_CHECK1(acos, a); VW_CHECK1(atan, a); VW_CHECK1(sinh, a); VW_CHECK1(cosh, a);
  VW_CHECK1(tanh, a); VW_CHECK1(exp, a); VW_CHECK1(log, a); VW_CHECK1(log10, a);
  VW_CHECK1(ceil, g); VW_CHECK1(floor, g); VW_CHECK1(sqrt, a); VW_CHECK1(asinh, a);
  VW_CHECK1(acosh, g); VW_CHECK1(atanh, a); VW_CHECK1(cbrt, a); VW_CHECK1(exp2, a);
  VW_CHECK1(expm1, a); VW_CHECK1(log2, a); VW_CHECK1(log1p, a); VW_CHECK1(tgamma, a);
  VW_CHECK1(lgamma, a); VW_CHECK1(round, g); VW_CHECK1(trunc, g); VW_CHECK1(abs, a);
#undef VW_CHECK1
  check(square(g), [](float v) { return v * v; }, g, "square");
  check(abs(-g), [](float v) { return v; }, g, "abs");
}

TEST(ImageMath, BinaryFunctionsWithImagesAndScalars) {
  ImageView<float> a = ramp(5, 2, 0.5f, 0.3f), b = ramp(5, 2, 2.0f, -0.4f);
  ImageView<float> r;
#define VW_CHECK2(fn)                                                                        \
  r = fn(a, b);                                                                              \
  for (int32 y = 0; y < 2; ++y)                                                              \
    for (int32 x = 0; x < 5; ++x) EXPECT_FLOAT_EQ(r(x, y), std::fn(a(x, y), b(x, y))) << #fn; \
  r = fn(a, 1.5f);                                                                           \
  for (int32 y = 0; y < 2; ++y)                                                              \
    for (int32 x = 0; x < 5; ++x) EXPECT_FLOAT_EQ(r(x, y), std::fn(a(x, y), 1.5f)) << #fn;   \
  r = fn(1.5f, b);                                                                           \
  for (int32 y = 0; y < 2; ++y)                                                              \
    for (int32 x = 0; x < 5; ++x) EXPECT_FLOAT_EQ(r(x, y), std::fn(1.5f, b(x, y))) << #fn;
  VW_CHECK2(atan2) VW_CHECK2(pow) VW_CHECK2(hypot) VW_CHECK2(copysign) VW_CHECK2(fdim)
  VW_CHECK2(min) VW_CHECK2(max)
#undef VW_CHECK2
}

TEST(ImageMath, GammaWithScalarAndPerPixelExponent) {
  ImageView<float> in = ramp(4, 4, 0.0f, 1.0f / 16);
  float const gamma = 1.8f;
  ImageView<float> out = pow(in, gamma);
  EXPECT_FLOAT_EQ(out(3, 3), std::pow(in(3, 3), gamma));
  ImageView<float> gamma_image(4, 4);
  for (int32 y = 0; y < 4; ++y)
    for (int32 x = 0; x < 4; ++x) gamma_image(x, y) = 1.0f + 0.1f * float(x);
  out = pow(in, gamma_image);
  EXPECT_FLOAT_EQ(out(2, 3), std::pow(in(2, 3), 1.2f));
}

TEST(ImageMath, FunctionsOnColorAndIntegerImages) {
  ImageView<PixelRGB<float>> c(1, 1);
  c(0, 0) = PixelRGB<float>(4, 9, 16);
  ImageView<PixelRGB<float>> r = sqrt(c);
  EXPECT_EQ(r(0, 0), PixelRGB<float>(2, 3, 4));
  r = max(c, 8.0f);
  EXPECT_EQ(r(0, 0), PixelRGB<float>(8, 9, 16));
  ImageView<PixelRGB<float>> limit(1, 1);
  limit(0, 0) = PixelRGB<float>(5, 5, 20);
  r = min(c, limit);
  EXPECT_EQ(r(0, 0), PixelRGB<float>(4, 5, 16));
  ImageView<int8> s(2, 1);
  s(0, 0) = -5, s(1, 0) = 3;
  ImageView<int> ar = abs(s);
  EXPECT_EQ(ar(0, 0), 5);
  EXPECT_EQ(ar(1, 0), 3);
}

TEST(ImageMath, ComplexImages) {
  ImageView<std::complex<float>> z(1, 1);
  z(0, 0) = {3, 4};
  ImageView<float> re = real(z), im = imag(z), mag = abs(z);
  EXPECT_EQ(re(0, 0), 3);
  EXPECT_EQ(im(0, 0), 4);
  EXPECT_FLOAT_EQ(mag(0, 0), 5);
  ImageView<std::complex<float>> cz = conj(z);
  EXPECT_EQ(cz(0, 0), std::complex<float>(3, -4));
  ImageView<float> f(1, 1);
  f(0, 0) = 2;
  ImageView<float> cf = conj(f);  // real stays real
  EXPECT_EQ(cf(0, 0), 2);
  ImageView<std::complex<float>> q = z / std::complex<float>(0, 0);
  EXPECT_EQ(q(0, 0), std::complex<float>(0, 0));
}

// ---- Masks -----------------------------------------------------------------------------

TEST(ImageMath, MasksPropagateThroughEveryOperation) {
  using M = PixelMask<float>;
  ImageView<M> a(3, 1), b(3, 1);
  a(0, 0) = M(4.0f), a(1, 0) = M(9.0f), a(2, 0) = M(16.0f);
  b(0, 0) = M(2.0f), b(1, 0) = M(3.0f), b(2, 0) = M(0.0f);
  a(1, 0).invalidate();
  ImageView<M> r = a + b;
  EXPECT_TRUE(r(0, 0).valid());
  EXPECT_FALSE(r(1, 0).valid());
  EXPECT_EQ(r(0, 0).child(), 6);
  r = a / b;
  EXPECT_EQ(r(0, 0).child(), 2);
  EXPECT_FALSE(r(1, 0).valid());
  EXPECT_TRUE(r(2, 0).valid());
  EXPECT_EQ(r(2, 0).child(), 0);  // division by zero in a valid pixel
  r = a * 2.0f;
  EXPECT_FALSE(r(1, 0).valid());
  EXPECT_EQ(r(2, 0).child(), 32);
  r = 1.0f - a;
  EXPECT_FALSE(r(1, 0).valid());
  r = -a;
  EXPECT_FALSE(r(1, 0).valid());
  r = sqrt(a);
  EXPECT_EQ(r(2, 0).child(), 4);
  EXPECT_FALSE(r(1, 0).valid());
  r = pow(a, b);
  EXPECT_FALSE(r(1, 0).valid());
  EXPECT_TRUE(r(0, 0).valid());
  r = max(a, 5.0f);
  EXPECT_FALSE(r(1, 0).valid());
  EXPECT_EQ(r(0, 0).child(), 5);
  // A masked operand with a plain one.
  ImageView<float> plain(3, 1);
  plain(1, 0) = 1;
  r = a + plain;
  EXPECT_FALSE(r(1, 0).valid());
  EXPECT_TRUE(r(0, 0).valid());
  r = b;
  r += a;
  EXPECT_FALSE(r(1, 0).valid());
  EXPECT_TRUE(r(2, 0).valid());
  EXPECT_EQ(r(2, 0).child(), 16);
  ImageView<PixelMask<PixelRGB<uint8>>> cm(1, 1);
  cm(0, 0) = PixelMask<PixelRGB<uint8>>(10, 20, 30);
  cm(0, 0).invalidate();
  auto sum = cm + cm;
  static_assert(std::is_same_v<pix<decltype(sum)>, PixelMask<PixelRGB<uint8>>>);
  EXPECT_FALSE(sum(0, 0).valid());
  cm(0, 0).validate();
  ImageView<PixelMask<PixelRGB<uint8>>> twice = cm + cm + cm + cm + cm + cm + cm + cm + cm;
  EXPECT_EQ(twice(0, 0), PixelMask<PixelRGB<uint8>>(90, 180, 255));
}

// ---- Laziness and tiling -----------------------------------------------------------------

TEST(ImageMath, ViewsAreLazy) {
  ImageView<float> a = ramp(4, 4);
  auto view = sqrt(a) + 1.0f;
  a(1, 1) = 16;  // after building the view: the view sees it
  EXPECT_FLOAT_EQ(view(1, 1), 5);
  EXPECT_EQ(view.cols(), 4);
  EXPECT_EQ(view.rows(), 4);
}

TEST(ImageMath, ParallelTilesEqualSerialResult) {
  ImageView<float> a = ramp(300, 257, 0.1f, 0.01f), b = ramp(300, 257, 5, -0.02f);
  auto expr = abs(a - b) * 0.5f + min(a, b) * a;
  ImageView<float> serial(300, 257), tiled(300, 257);
  rasterize(expr, serial, {1, Vector2i(expr.cols(), expr.rows())});  // one tile, serially
  rasterize(expr, tiled, RasterizeOptions{2, Vector2i(0, 7), nullptr});
  for (int32 y = 0; y < 257; ++y)
    for (int32 x = 0; x < 300; ++x) {
      ASSERT_EQ(serial(x, y), tiled(x, y));
      float const e = std::abs(a(x, y) - b(x, y)) * 0.5f + std::min(a(x, y), b(x, y)) * a(x, y);
      ASSERT_FLOAT_EQ(serial(x, y), e);
    }
}

} // namespace
