// Tests of <vw/Image/MaskViews.h> (table 4.11).
#include <vw/Image/Algorithms.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/MaskViews.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/PixelTypes.h>

#include <gtest/gtest.h>

#include "ViewTestSupport.h"

#include <string>
#include <type_traits>
#include <vector>

namespace {
using namespace vw;

/// An image from rows of digits ('.' is 0).
ImageView<float> digits(std::vector<std::string> const& rows) {
  ImageView<float> im(int32(rows[0].size()), int32(rows.size()));
  for (int32 y = 0; y < im.rows(); ++y)
    for (int32 x = 0; x < im.cols(); ++x) im(x, y) = rows[y][x] == '.' ? 0.0f : float(rows[y][x] - '0');
  return im;
}

/// The validity of every pixel as rows of 'v' (valid) and 'x' (invalid).
template <class V> std::vector<std::string> validity(V const& view) {
  ImageView<view_pixel_t<V>> im = view;
  std::vector<std::string> out(im.rows());
  for (int32 y = 0; y < im.rows(); ++y)
    for (int32 x = 0; x < im.cols(); ++x) out[y] += is_valid(im(x, y)) ? 'v' : 'x';
  return out;
}

TEST(MaskViews, CreateMaskByValue) {
  ImageView<float> im = digits({"1.2", "3.."});
  auto m = create_mask(im);
  static_assert(std::is_same_v<view_pixel_t<decltype(m)>, PixelMask<float>>);
  EXPECT_EQ(validity(m), (std::vector<std::string>{"vxv", "vxx"}));
  EXPECT_EQ(m(2, 0), PixelMask<float>(2.0f));
  EXPECT_EQ(validity(create_mask(im, 3)), (std::vector<std::string>{"vvv", "xvv"}));
  // Lazy: later changes show.
  im(1, 0) = 5;
  EXPECT_TRUE(m(1, 0).valid());
  // Compound pixels: equal in every channel; a scalar stands for all channels.
  ImageView<PixelRGB<uint8>> rgb(3, 1);
  rgb(1, 0) = PixelRGB<uint8>(0, 0, 1);
  rgb(2, 0) = PixelRGB<uint8>(7, 7, 7);
  EXPECT_EQ(validity(create_mask(rgb)), (std::vector<std::string>{"xvv"}));
  EXPECT_EQ(validity(create_mask(rgb, 7)), (std::vector<std::string>{"vvx"}));
  EXPECT_EQ(validity(create_mask(rgb, PixelRGB<uint8>(0, 0, 1))), (std::vector<std::string>{"vxv"}));
}

TEST(MaskViews, CreateMaskByRangeIsInclusive) {
  ImageView<float> im = digits({"0123456"});
  EXPECT_EQ(validity(create_mask(im, 2, 4)), (std::vector<std::string>{"xxvvvxx"}));
  EXPECT_EQ(validity(create_mask(im, 2.5, 4.5)), (std::vector<std::string>{"xxxvvxx"}));
  ImageView<PixelRGB<float>> rgb(2, 1);
  rgb(0, 0) = PixelRGB<float>(0.5f, 0.5f, 0.5f);
  rgb(1, 0) = PixelRGB<float>(0.5f, 1.5f, 0.5f);
  EXPECT_EQ(validity(create_mask(rgb, 0, 1)), (std::vector<std::string>{"vx"}))
      << "one channel out of range invalidates the pixel";
  EXPECT_EQ(validity(create_mask(rgb, PixelRGB<float>(0, 1, 0), PixelRGB<float>(1, 2, 1))),
            (std::vector<std::string>{"xv"}));
}

TEST(MaskViews, ApplyMaskReplacesInvalidPixels) {
  ImageView<float> im = digits({"1.2"});
  auto applied = apply_mask(create_mask(im));
  static_assert(std::is_same_v<view_pixel_t<decltype(applied)>, float>);
  ImageView<float> out = applied;
  EXPECT_EQ(out(0, 0), 1);
  EXPECT_EQ(out(1, 0), 0);
  out = apply_mask(create_mask(im), 9);
  EXPECT_EQ(out(1, 0), 9);
  EXPECT_EQ(out(2, 0), 2);
  ImageView<PixelMask<PixelRGB<float>>> m(2, 1);
  m(0, 0) = PixelMask<PixelRGB<float>>(0.1f, 0.2f, 0.3f);
  ImageView<PixelRGB<float>> white = apply_mask(m, 1.0);
  EXPECT_EQ(white(0, 0), PixelRGB<float>(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(white(1, 0), PixelRGB<float>(1, 1, 1));
}

TEST(MaskViews, CopyUnionIntersect) {
  ImageView<float> values = digits({"1234"});
  ImageView<PixelMask<float>> a = create_mask(digits({"11.."}));
  ImageView<PixelMask<float>> b = create_mask(digits({"1.1."}));
  auto copied = copy_mask(values, b);
  EXPECT_EQ(validity(copied), (std::vector<std::string>{"vxvx"}));
  EXPECT_EQ(copied(2, 0).child(), 3.0f);
  EXPECT_EQ(copied(1, 0).child(), 2.0f) << "invalid pixels keep their values";
  EXPECT_EQ(validity(copy_mask(a, b)), (std::vector<std::string>{"vxvx"}));
  EXPECT_EQ(validity(union_mask(a, b)), (std::vector<std::string>{"vvvx"}));
  EXPECT_EQ(validity(intersect_mask(a, b)), (std::vector<std::string>{"vxxx"}));
  ImageView<PixelMask<float>> u = union_mask(copy_mask(values, a), b);
  EXPECT_EQ(u(2, 0), PixelMask<float>(3.0f)) << "im's values, either's validity";
  EXPECT_THROW(union_mask(a, ImageView<float>(3, 1)), ArgumentErr);
}

TEST(MaskViews, InvertValidateInvalidate) {
  ImageView<PixelMask<float>> m = create_mask(digits({"1.3"}));
  EXPECT_EQ(validity(invert_mask(m)), (std::vector<std::string>{"xvx"}));
  EXPECT_EQ(validity(validate_mask(m)), (std::vector<std::string>{"vvv"}));
  EXPECT_EQ(validity(invalidate_mask(m)), (std::vector<std::string>{"xxx"}));
  EXPECT_EQ(invalidate_mask(m)(2, 0).child(), 3.0f);
  EXPECT_EQ(validity(invert_mask(invert_mask(m))), validity(m));
  // An unmasked image is all valid.
  auto v = validate_mask(digits({"12"}));
  static_assert(std::is_same_v<view_pixel_t<decltype(v)>, PixelMask<float>>);
  EXPECT_EQ(validity(invert_mask(digits({"12"}))), (std::vector<std::string>{"xx"}));
}

TEST(MaskViews, MaskToAlphaIsPremultiplied) {
  ImageView<PixelMask<PixelRGB<uint8>>> m(2, 1);
  m(0, 0) = PixelMask<PixelRGB<uint8>>(10, 20, 30);
  m(1, 0) = PixelMask<PixelRGB<uint8>>::with_validity(PixelRGB<uint8>(40, 50, 60), false);
  ImageView<PixelRGBA<uint8>> a = mask_to_alpha(m);
  EXPECT_EQ(a(0, 0), PixelRGBA<uint8>(10, 20, 30, 255));
  EXPECT_EQ(a(1, 0), PixelRGBA<uint8>(0, 0, 0, 0));
  ImageView<PixelMask<PixelRGB<uint8>>> back = alpha_to_mask(a);
  EXPECT_EQ(back(0, 0), m(0, 0));
  EXPECT_FALSE(back(1, 0).valid());

  ImageView<PixelMask<PixelGray<float>>> g(2, 1);
  g(0, 0) = PixelMask<PixelGray<float>>(PixelGray<float>(0.5f));
  ImageView<PixelGrayA<float>> ga = mask_to_alpha(g);
  EXPECT_EQ(ga(0, 0), PixelGrayA<float>(0.5f, 1.0f));
  EXPECT_EQ(ga(1, 0), PixelGrayA<float>(0.0f, 0.0f));
  auto scalar = mask_to_alpha(create_mask(digits({"2."})));
  static_assert(std::is_same_v<view_pixel_t<decltype(scalar)>, PixelGrayA<float>>);
  EXPECT_EQ(scalar(0, 0), PixelGrayA<float>(2.0f, 1.0f));

  // Partly transparent pixels are un-premultiplied.
  ImageView<PixelGrayA<float>> half(1, 1);
  half(0, 0) = PixelGrayA<float>(0.25f, 0.5f);
  ImageView<PixelMask<PixelGray<float>>> hm = alpha_to_mask(half);
  EXPECT_TRUE(hm(0, 0).valid());
  EXPECT_EQ(hm(0, 0).child(), PixelGray<float>(0.5f));
}

TEST(MaskViews, EdgeMaskScansRowsAndColumnsInward) {
  // A rotated image's data inside a zero border, with a zero inside the data.
  ImageView<float> im = digits({".......",
                                "...1...",
                                "..123..",
                                ".12.45.",
                                "..345..",
                                "...5...",
                                "......."});
  // The border becomes invalid, and so does the first data pixel each scan meets; the
  // interior zero at (3, 3) is not reached and stays valid.
  std::vector<std::string> const expected = {"xxxxxxx",
                                             "xxxxxxx",
                                             "xxxvxxx",
                                             "xxvvvxx",
                                             "xxxvxxx",
                                             "xxxxxxx",
                                             "xxxxxxx"};
  auto e = edge_mask(im);
  static_assert(std::is_same_v<view_pixel_t<decltype(e)>, PixelMask<float>>);
  EXPECT_EQ(validity(e), expected) << "rasterized";
  // Random access gives the same answer.
  for (int32 y = 0; y < im.rows(); ++y)
    for (int32 x = 0; x < im.cols(); ++x)
      EXPECT_EQ(e(x, y).valid(), expected[y][x] == 'v') << x << "," << y;
  EXPECT_EQ(e(3, 2).child(), 2.0f);
  EXPECT_EQ(e(3, 1).child(), 1.0f);  // invalid, value kept
}

TEST(MaskViews, EdgeMaskColumnsReachTheBorderToo) {
  // (2, 0) is blank and touches the top border: the column scan crosses it and stops at
  // (2, 1), which becomes invalid; a row scan alone would keep both.
  ImageView<float> im = digits({"11.11",
                                "11111",
                                "11111",
                                "11111",
                                "11111"});
  std::vector<std::string> const expected = {"xxxxx",
                                             "xvxvx",
                                             "xvvvx",
                                             "xvvvx",
                                             "xxxxx"};
  EXPECT_EQ(validity(edge_mask(im)), expected);
  // Another value, and tile-by-tile rasterization (one row per tile, two threads).
  ImageView<float> nines = digits({"99999",
                                   "91119",
                                   "91919",
                                   "91119",
                                   "99999"});
  ImageView<PixelMask<float>> out(5, 5);
  rasterize(edge_mask(nines, 9), out, RasterizeOptions{2, Vector2i(0, 1), nullptr});
  EXPECT_EQ(validity(out), (std::vector<std::string>{"xxxxx", "xxxxx", "xxvxx", "xxxxx", "xxxxx"}));
  // Copies share the scans' result and give the same pixels.
  auto e = edge_mask(im);
  auto copy_of_e = e;
  EXPECT_EQ(validity(copy_of_e), expected);
  EXPECT_EQ(validity(e), expected);
}

TEST(MaskViews, EdgeMaskOfMaskedAndColorImages) {
  // Invalid input pixels are blank for the scans and stay invalid.
  ImageView<PixelMask<float>> m = create_mask(digits({"7777",
                                                      "5.37",
                                                      "7777"}), 5);
  EXPECT_EQ(validity(m), (std::vector<std::string>{"vvvv", "xvvv", "vvvv"}));
  // Row 1: (0) invalid and (1) zero are crossed from the left, (2) is the first met.
  EXPECT_EQ(validity(edge_mask(m)), (std::vector<std::string>{"xxxx", "xxxx", "xxxx"}));
  ImageView<PixelMask<float>> m5 = create_mask(digits({"77777",
                                                       "7.737",
                                                       "75777",
                                                       "77777"}), 5);
  EXPECT_EQ(validity(edge_mask(m5)), (std::vector<std::string>{"xxxxx", "xvvvx", "xxvvx", "xxxxx"}));
  ImageView<PixelRGB<uint8>> rgb(4, 3);
  for (int32 y = 0; y < 3; ++y)
    for (int32 x = 0; x < 4; ++x) rgb(x, y) = PixelRGB<uint8>(0, 1, 0);
  rgb(1, 1) = PixelRGB<uint8>(0, 0, 0);
  EXPECT_EQ(validity(edge_mask(rgb)), (std::vector<std::string>{"xxxx", "xvvx", "xxxx"}));
  // Degenerate sizes: one pixel is its own first pixel met.
  EXPECT_EQ(validity(edge_mask(ImageView<float>(1, 1))), (std::vector<std::string>{"x"}));
  EXPECT_EQ(validity(edge_mask(digits({"3"}))), (std::vector<std::string>{"x"}));
  ImageView<PixelMask<float>> empty = edge_mask(ImageView<float>());
  EXPECT_EQ(empty.cols(), 0);
}

TEST(MaskViews, MaskPropagatesThroughImageMath) {
  ImageView<PixelMask<float>> a = create_mask(digits({"12.4"}));
  ImageView<PixelMask<float>> b = create_mask(digits({"1.34"}));
  ImageView<PixelMask<float>> sum = a + b;
  EXPECT_EQ(validity(sum), (std::vector<std::string>{"vxxv"}));
  EXPECT_EQ(sum(3, 0), PixelMask<float>(8.0f));
  ImageView<PixelMask<float>> scaled = 2.0f * a - 1.0f;
  EXPECT_EQ(validity(scaled), (std::vector<std::string>{"vvxv"}));
  EXPECT_EQ(scaled(1, 0), PixelMask<float>(3.0f));
  ImageView<float> filled = apply_mask(a * b, -1);
  EXPECT_EQ(filled(0, 0), 1.0f);
  EXPECT_EQ(filled(1, 0), -1.0f);
  EXPECT_EQ(filled(3, 0), 16.0f);
}

TEST(MaskViews, BlobIndexAndGrassfireOfCreatedMasks) {
  // The figure 3.2 pipeline: normalize(channel_cast<float>(blob_index(create_mask(pattern)))).
  ImageView<float> pattern = digits({"11..1",
                                     ".....",
                                     "..11.",
                                     "1...."});
  ImageView<uint32> b = blob_index(create_mask(pattern));
  EXPECT_EQ(b(0, 0), 1u);
  EXPECT_EQ(b(1, 0), 1u);
  EXPECT_EQ(b(4, 0), 2u);
  EXPECT_EQ(b(3, 2), 3u);
  EXPECT_EQ(b(0, 3), 4u);
  EXPECT_EQ(b(0, 1), 0u);
  ImageView<float> n = normalize(per_pixel_filter(b, [](uint32 v) { return float(v); }));
  EXPECT_EQ(n(0, 3), 1.0f);
  EXPECT_EQ(n(4, 0), 0.5f);
  ImageView<int32> g = grassfire(create_mask(pattern));
  EXPECT_EQ(g(2, 2), 1);
  EXPECT_EQ(g(1, 1), 0);
}

// ---- What edge_mask reads (source_bbox) -------------------------------------------------------

TEST(MaskViews, EdgeMaskSourceBBoxIsTheWholeImage) {
  // A pixel depends on the scans of its row and of its column, which reach all four borders.
  ImageView<float> im = test::random_image(12, 9, 3);
  for (int32 x = 0; x < 12; ++x) im(x, 0) = im(x, 8) = 0.0f;  // blank rows to scan through
  for (int32 y = 0; y < 9; ++y) im(0, y) = 0.0f;
  auto const m = edge_mask(im);
  EXPECT_EQ(m.source_bbox(BBox2i(5, 4, 1, 1)), BBox2i(0, 0, 12, 9));
  EXPECT_TRUE(m.source_bbox(BBox2i()).empty());
  for (BBox2i const& out : test::source_bbox_regions(im.cols(), im.rows()))
    if (bounding_box(im).contains(out))
      test::expect_source_bbox_right(im, [](auto const& c) { return edge_mask(c); }, out);
}

} // namespace
