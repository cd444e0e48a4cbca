// Tests of <vw/Image/Algorithms.h> with hand-computed answers.
#include <vw/Image/Algorithms.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/PixelTypes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <numeric>
#include <queue>
#include <string>
#include <vector>

namespace {
using namespace vw;

/// An image from rows of characters: '.' is 0, a digit d is d, any other character 1.
ImageView<uint8> pattern(std::vector<std::string> const& rows) {
  ImageView<uint8> im(rows.empty() ? 0 : int32(rows[0].size()), int32(rows.size()));
  for (int32 y = 0; y < im.rows(); ++y)
    for (int32 x = 0; x < im.cols(); ++x) {
      char const c = rows[y][x];
      im(x, y) = c == '.' ? 0 : (c >= '0' && c <= '9') ? uint8(c - '0') : 1;
    }
  return im;
}

template <class T> std::vector<std::vector<T>> as_rows(ImageView<T> const& im) {
  std::vector<std::vector<T>> out(im.rows());
  for (int32 y = 0; y < im.rows(); ++y)
    for (int32 x = 0; x < im.cols(); ++x) out[y].push_back(im(x, y));
  return out;
}

/// A hand-made flip: pixel (x, y) reads (x, rows - 1 - y) of the child.
template <class V> class FlipRows : public ImageViewBase<FlipRows<V>> {
public:
  using pixel_type = typename V::pixel_type;
  using result_type = pixel_type;
  explicit FlipRows(V v) : m_v(v) {}
  int32 cols() const { return m_v.cols(); }
  int32 rows() const { return m_v.rows(); }
  int32 planes() const { return m_v.planes(); }
  result_type operator()(int32 x, int32 y, int32 p = 0) const { return m_v(x, rows() - 1 - y, p); }
  FlipRows const& prerasterize(BBox2i const&) const { return *this; }

private:
  V m_v;
};

ImageView<float> ramp(int32 cols, int32 rows) {
  ImageView<float> im(cols, rows);
  std::iota(im.begin(), im.end(), 0.0f);
  return im;
}

TEST(Algorithms, CopyIsDeepAndIndependent) {
  ImageView<float> a = ramp(5, 4);
  ImageView<float> b = copy(a);
  ASSERT_EQ(b.cols(), 5);
  ASSERT_EQ(b.rows(), 4);
  EXPECT_NE(a.data(), b.data());
  EXPECT_TRUE(b.unique());
  a(2, 3) = -1;
  EXPECT_EQ(b(2, 3), 17);
  b(0, 0) = 99;
  EXPECT_EQ(a(0, 0), 0);
  // Of a lazy view: the view's pixel type.
  auto doubled = copy(per_pixel_filter(a, [](float v) { return double(v) * 2; }));
  static_assert(std::is_same_v<decltype(doubled), ImageView<double>>);
  EXPECT_EQ(doubled(1, 0), 2.0);
  // Multi-plane and empty images.
  ImageView<int> planes(2, 2, 3);
  planes(1, 1, 2) = 5;
  ImageView<int> cp = copy(planes);
  EXPECT_EQ(cp.planes(), 3);
  EXPECT_EQ(cp(1, 1, 2), 5);
  EXPECT_EQ(copy(ImageView<int>()).cols(), 0);
}

TEST(Algorithms, SelfAssignmentOfAMovingViewIsRightWithOrWithoutCopy) {
  ImageView<float> im = ramp(3, 4);
  im = copy(FlipRows<ImageView<float>>(im));
  for (int32 y = 0; y < 4; ++y)
    for (int32 x = 0; x < 3; ++x) EXPECT_EQ(im(x, y), float((3 - y) * 3 + x)) << x << "," << y;
  // Without copy(): FlipRows tells nothing of what it reads, so the assignment goes through
  // a temporary (Aliasing.h) and no row is read after it was overwritten.
  ImageView<float> direct = ramp(3, 4);
  direct = FlipRows<ImageView<float>>(direct);
  for (int32 y = 0; y < 4; ++y)
    for (int32 x = 0; x < 3; ++x) EXPECT_EQ(direct(x, y), float((3 - y) * 3 + x)) << x << "," << y;
}

TEST(Algorithms, FillWholeImagesAndStridedChannels) {
  ImageView<PixelRGB<uint8>> rgb(4, 3);
  fill(rgb, PixelRGB<uint8>(1, 2, 3));
  for (auto const& p : rgb) EXPECT_EQ(p, PixelRGB<uint8>(1, 2, 3));
  ImageView<double> d(3, 3, 2);
  fill(d, 2);  // converted to the pixel type
  EXPECT_EQ(d(2, 2, 1), 2.0);

  // fill(select_channel(rgba, 3), 1.0) by hand: a StridedView onto the alpha channel.
  ImageView<PixelRGBA<float>> rgba(5, 3);
  fill(rgba, PixelRGBA<float>(0.25f, 0.5f, 0.75f, 0.0f));
  float* base = reinterpret_cast<float*>(rgba.data());
  fill(StridedView<float>(rgba.buffer(), base + 3, rgba.cols(), rgba.rows(), 1, 4,
                          rgba.rstride() * 4, rgba.pstride() * 4),
       1.0);
  for (auto const& p : rgba) EXPECT_EQ(p, PixelRGBA<float>(0.25f, 0.5f, 0.75f, 1.0f));

  // A crop, through a named StridedView.
  ImageView<int> big(6, 5);
  StridedView<int> window(big.buffer(), &big(1, 2), 3, 2, 1, 1, big.rstride(), big.pstride());
  fill(window, 7);
  int total = 0;
  for (int v : big) total += v;
  EXPECT_EQ(total, 7 * 6);
  EXPECT_EQ(big(1, 2), 7);
  EXPECT_EQ(big(3, 3), 7);
  EXPECT_EQ(big(4, 3), 0);
  EXPECT_EQ(big(1, 4), 0);
}

TEST(Algorithms, ClampValuesAndDefaults) {
  ImageView<float> im(4, 1);
  im(0, 0) = -0.5f;
  im(1, 0) = 0.3f;
  im(2, 0) = 0.8f;
  im(3, 0) = 1.7f;
  ImageView<float> c = clamp(im);
  EXPECT_EQ(as_rows(c)[0], (std::vector<float>{0.0f, 0.3f, 0.8f, 1.0f}));
  c = clamp(im, 0.5);
  EXPECT_EQ(as_rows(c)[0], (std::vector<float>{0.0f, 0.3f, 0.5f, 0.5f}));
  c = clamp(im, 0.25, 0.75);
  EXPECT_EQ(as_rows(c)[0], (std::vector<float>{0.25f, 0.3f, 0.75f, 0.75f}));
  // Lazy: the view sees later changes.
  auto lazy = clamp(im, 0.25, 0.75);
  im(1, 0) = 0.0f;
  EXPECT_EQ(lazy(1, 0), 0.25f);
  // Per channel, integer, and self-assignment.
  ImageView<PixelRGB<uint8>> rgb(1, 1);
  rgb(0, 0) = PixelRGB<uint8>(10, 100, 250);
  rgb = clamp(rgb, 50, 200);
  EXPECT_EQ(rgb(0, 0), PixelRGB<uint8>(50, 100, 200));
  ImageView<int> ints(2, 1);
  ints(0, 0) = -5;
  ints(1, 0) = 1 << 30;
  ImageView<int> ci = clamp(ints);
  EXPECT_EQ(ci(0, 0), 0);
  EXPECT_EQ(ci(1, 0), 1 << 30) << "the integer default high is the numeric max";
}

TEST(Algorithms, ThresholdValuesAndDefaults) {
  ImageView<float> im(5, 1);
  float const v[] = {-1.0f, 0.0f, 0.25f, 0.5f, 0.9f};
  for (int i = 0; i < 5; ++i) im(i, 0) = v[i];
  ImageView<float> t = threshold(im);
  EXPECT_EQ(as_rows(t)[0], (std::vector<float>{0, 0, 1, 1, 1}));
  t = threshold(im, 0.5);
  EXPECT_EQ(as_rows(t)[0], (std::vector<float>{0, 0, 0, 0, 1})) << "strictly greater is high";
  t = threshold(im, 0.2, 4);
  EXPECT_EQ(as_rows(t)[0], (std::vector<float>{0, 0, 4, 4, 4}));
  t = threshold(im, 0.2, -2, 3);
  EXPECT_EQ(as_rows(t)[0], (std::vector<float>{-2, -2, 3, 3, 3}));
  ImageView<uint8> g = pattern({"05.9"});
  ImageView<uint8> tg = threshold(g, 4);
  EXPECT_EQ(as_rows(tg)[0], (std::vector<uint8>{0, 255, 0, 255}));
  ImageView<PixelRGB<float>> rgb(1, 1);
  rgb(0, 0) = PixelRGB<float>(0.2f, 0.6f, 0.4f);
  ImageView<PixelRGB<float>> trgb = threshold(rgb, 0.5);
  EXPECT_EQ(trgb(0, 0), PixelRGB<float>(0, 1, 0));
  // The threshold is compared in the channel type for floats, in double for integers.
  ImageView<float> tenth(1, 1);
  tenth(0, 0) = 0.1f;
  EXPECT_EQ(threshold(tenth, 0.1)(0, 0), 0.0f) << "0.1f is not greater than 0.1 as a float";
  ImageView<uint8> mid(2, 1);
  mid(0, 0) = 127;
  mid(1, 0) = 128;
  EXPECT_EQ(threshold(mid, 127.5)(0, 0), 0);
  EXPECT_EQ(threshold(mid, 127.5)(1, 0), 255);
}

TEST(Algorithms, NormalizeSpansTheRange) {
  ImageView<float> im(4, 1);
  float const v[] = {2.0f, 4.0f, 3.0f, 6.0f};
  for (int i = 0; i < 4; ++i) im(i, 0) = v[i];
  ImageView<float> n = normalize(im);
  EXPECT_EQ(as_rows(n)[0], (std::vector<float>{0.0f, 0.5f, 0.25f, 1.0f}));
  n = normalize(im, 8);
  EXPECT_EQ(as_rows(n)[0], (std::vector<float>{0.0f, 4.0f, 2.0f, 8.0f}));
  n = normalize(im, -1, 1);
  EXPECT_EQ(as_rows(n)[0], (std::vector<float>{-1.0f, 0.0f, -0.5f, 1.0f}));
  // The range was taken when normalize was called.
  auto lazy = normalize(im);
  im(3, 0) = 10.0f;
  EXPECT_EQ(lazy(3, 0), 2.0f);
  // The explicit-range form is purely lazy.
  EXPECT_EQ(normalize(im, 0, 10, 0, 1)(3, 0), 1.0f);
  // Integer channels round; the default high is the channel max.
  ImageView<uint8> g = pattern({"1234"});
  ImageView<uint8> ng = normalize(g);
  EXPECT_EQ(as_rows(ng)[0], (std::vector<uint8>{0, 85, 170, 255}));
  // Integer results outside the channel's limits saturate.
  ImageView<uint8> sat = normalize(g, 2, 3, 0, 255);
  EXPECT_EQ(as_rows(sat)[0], (std::vector<uint8>{0, 0, 255, 255}));
  // One value maps to low; a constant image does not divide by zero.
  ImageView<float> flat(3, 2);
  fill(flat, 7.0f);
  ImageView<float> nf = normalize(flat, 0.5, 1);
  for (float x : nf) EXPECT_EQ(x, 0.5f);
  // Color: the min and max are over all channels together.
  ImageView<PixelRGB<float>> rgb(2, 1);
  rgb(0, 0) = PixelRGB<float>(1, 2, 3);
  rgb(1, 0) = PixelRGB<float>(5, 4, 3);
  ImageView<PixelRGB<float>> nrgb = normalize(rgb);
  EXPECT_EQ(nrgb(0, 0), PixelRGB<float>(0, 0.25f, 0.5f));
  EXPECT_EQ(nrgb(1, 0), PixelRGB<float>(1, 0.75f, 0.5f));
}

TEST(Algorithms, NormalizeAndReductionsOfMaskedImages) {
  ImageView<PixelMask<float>> m(3, 1);
  m(0, 0) = PixelMask<float>(2.0f);
  m(1, 0) = PixelMask<float>::with_validity(100.0f, false);
  m(2, 0) = PixelMask<float>(4.0f);
  float lo = 0, hi = 0;
  min_max_channel_values(m, lo, hi);
  EXPECT_EQ(lo, 2.0f);
  EXPECT_EQ(hi, 4.0f);
  EXPECT_EQ(count_valid_pixels(m), 2u);
  EXPECT_EQ(sum_of_pixel_values(m), 6.0);
  EXPECT_EQ(mean_pixel_value(m), 3.0);
  ImageView<PixelMask<float>> n = normalize(m);
  EXPECT_EQ(n(0, 0), PixelMask<float>(0.0f));
  EXPECT_EQ(n(2, 0), PixelMask<float>(1.0f));
  EXPECT_FALSE(n(1, 0).valid()) << "validity is kept";
  ImageView<PixelMask<float>> c = clamp(m, 3);
  EXPECT_EQ(c(0, 0), PixelMask<float>(2.0f));
  EXPECT_EQ(c(2, 0), PixelMask<float>(3.0f));
  EXPECT_FALSE(c(1, 0).valid());

  ImageView<PixelMask<float>> none(2, 2);  // all invalid
  EXPECT_THROW(min_max_channel_values(none, lo, hi), ArgumentErr);
  EXPECT_THROW(mean_pixel_value(none), ArgumentErr);
  EXPECT_EQ(sum_of_pixel_values(none), 0.0);
  ImageView<PixelMask<float>> nn = normalize(none);  // nothing to span: unchanged
  EXPECT_FALSE(nn(0, 0).valid());
}

TEST(Algorithms, SumAndMeanOfColorImages) {
  ImageView<PixelRGB<uint8>> rgb(2, 1);
  rgb(0, 0) = PixelRGB<uint8>(200, 1, 2);
  rgb(1, 0) = PixelRGB<uint8>(250, 3, 5);
  auto sum = sum_of_pixel_values(rgb);
  static_assert(std::is_same_v<decltype(sum), PixelRGB<uint64>>);
  EXPECT_EQ(sum, PixelRGB<uint64>(450, 4, 7));
  auto mean = mean_pixel_value(rgb);
  static_assert(std::is_same_v<decltype(mean), PixelRGB<double>>);
  EXPECT_EQ(mean, PixelRGB<double>(225, 2, 3.5));
  uint8 lo = 0, hi = 0;
  min_max_channel_values(rgb, lo, hi);
  EXPECT_EQ(lo, 1);
  EXPECT_EQ(hi, 250);
}

TEST(Algorithms, MinMaxPixelValuesAreComponentWiseOverValidPixels) {
  ImageView<PixelMask<Vector2f>> d(3, 2);
  d(0, 0) = PixelMask<Vector2f>(Vector2f(-3, 7));
  d(1, 0) = PixelMask<Vector2f>(Vector2f(5, -2));
  d(2, 0) = PixelMask<Vector2f>::with_validity(Vector2f(-100, 100), false);  // ignored
  d(0, 1) = PixelMask<Vector2f>(Vector2f(1, 1));
  d(1, 1) = PixelMask<Vector2f>(Vector2f(0, 9));
  d(2, 1) = PixelMask<Vector2f>::with_validity(Vector2f(50, -50), false);
  Vector2f lo, hi;
  min_max_pixel_values(d, lo, hi);
  EXPECT_EQ(lo, Vector2f(-3, -2));  // no single pixel holds either
  EXPECT_EQ(hi, Vector2f(5, 9));
  PixelMask<Vector2f> mlo, mhi;  // into masked pixels: valid
  min_max_pixel_values(d, mlo, mhi);
  EXPECT_TRUE(mlo.valid());
  EXPECT_EQ(mhi.child(), Vector2f(5, 9));

  ImageView<PixelRGB<uint8>> rgb(2, 1);
  rgb(0, 0) = PixelRGB<uint8>(200, 1, 9);
  rgb(1, 0) = PixelRGB<uint8>(250, 3, 5);
  PixelRGB<uint8> a, b;
  min_max_pixel_values(per_pixel_filter(rgb, [](PixelRGB<uint8> p) { return p; }), a, b);  // lazy
  EXPECT_EQ(a, PixelRGB<uint8>(200, 1, 5));
  EXPECT_EQ(b, PixelRGB<uint8>(250, 3, 9));

  ImageView<PixelMask<Vector2f>> none(2, 2);
  EXPECT_THROW(min_max_pixel_values(none, lo, hi), ArgumentErr);
}

TEST(Algorithms, GrassfireKnownAnswers) {
  // A solid 5x5 block: outside counts as zero, so distances grow towards the middle.
  auto g = grassfire(pattern({"#####", "#####", "#####", "#####", "#####"}));
  static_assert(std::is_same_v<decltype(g), ImageView<int32>>);
  EXPECT_EQ(as_rows(g), (std::vector<std::vector<int32>>{{1, 1, 1, 1, 1},
                                                         {1, 2, 2, 2, 1},
                                                         {1, 2, 3, 2, 1},
                                                         {1, 2, 2, 2, 1},
                                                         {1, 1, 1, 1, 1}}));
  // Interior zeros, and Manhattan (not chessboard) distance around them.
  g = grassfire(pattern({"#######", "#######", "###.###", "#######", "#######"}));
  EXPECT_EQ(as_rows(g), (std::vector<std::vector<int32>>{{1, 1, 1, 1, 1, 1, 1},
                                                         {1, 2, 2, 1, 2, 2, 1},
                                                         {1, 2, 1, 0, 1, 2, 1},
                                                         {1, 2, 2, 1, 2, 2, 1},
                                                         {1, 1, 1, 1, 1, 1, 1}}));
  // A wide strip: along a row the border is far, the zero row above is near.
  g = grassfire(pattern({".........", "#########", "#########", "#########"}));
  EXPECT_EQ(as_rows(g), (std::vector<std::vector<int32>>{{0, 0, 0, 0, 0, 0, 0, 0, 0},
                                                         {1, 1, 1, 1, 1, 1, 1, 1, 1},
                                                         {1, 2, 2, 2, 2, 2, 2, 2, 1},
                                                         {1, 1, 1, 1, 1, 1, 1, 1, 1}}));
  // A single row of 7 non-zero pixels: distance to either end.
  g = grassfire(pattern({"#######"}));
  EXPECT_EQ(as_rows(g)[0], (std::vector<int32>{1, 1, 1, 1, 1, 1, 1}))
      << "rows above and below are outside, hence zero";
  // Values other than 1 are non-zero too; zeros are zero.
  g = grassfire(pattern({"9.5", "...", "..."}));
  EXPECT_EQ(as_rows(g), (std::vector<std::vector<int32>>{{1, 0, 1}, {0, 0, 0}, {0, 0, 0}}));
}

TEST(Algorithms, GrassfireMatchesBruteForce) {
  // A pseudo-random pattern against the definition.
  int32 const cols = 23, rows = 17;
  ImageView<float> im(cols, rows);
  uint32 s = 12345;
  for (auto& v : im) {
    s = s * 1103515245u + 12345u;
    v = ((s >> 16) % 7 == 0) ? 0.0f : 1.0f;
  }
  ImageView<int32> g = grassfire(im);
  for (int32 y = 0; y < rows; ++y)
    for (int32 x = 0; x < cols; ++x) {
      int32 best = std::min({x + 1, y + 1, cols - x, rows - y});
      if (im(x, y) == 0) best = 0;
      for (int32 j = 0; j < rows; ++j)
        for (int32 i = 0; i < cols; ++i)
          if (im(i, j) == 0) best = std::min(best, std::abs(i - x) + std::abs(j - y));
      ASSERT_EQ(g(x, y), best) << x << "," << y;
    }
}

TEST(Algorithms, GrassfireOfMaskedImagesAndEdgeCases) {
  ImageView<PixelMask<float>> m(3, 3);
  fill(m, PixelMask<float>(1.0f));
  EXPECT_EQ(grassfire(m)(1, 1), 2);
  m(1, 0).invalidate();
  EXPECT_EQ(grassfire(m)(1, 1), 1) << "an invalid pixel counts as zero";
  EXPECT_EQ(grassfire(ImageView<float>()).cols(), 0);
  ImageView<float> one(1, 1);
  EXPECT_EQ(grassfire(one)(0, 0), 0);
  one(0, 0) = 3;
  EXPECT_EQ(grassfire(one)(0, 0), 1);
  ImageView<float> zeros(4, 3);
  for (int32 v : grassfire(zeros)) EXPECT_EQ(v, 0);
  ImageView<PixelMask<float>> invalid(4, 3);
  for (int32 v : grassfire(invalid)) EXPECT_EQ(v, 0);
  // Compound pixels: zero only when every channel is.
  ImageView<PixelRGB<uint8>> rgb(1, 1);
  EXPECT_EQ(grassfire(rgb)(0, 0), 0);
  rgb(0, 0) = PixelRGB<uint8>(0, 0, 1);
  EXPECT_EQ(grassfire(rgb)(0, 0), 1);
}

ImageView<PixelMask<uint8>> mask_of(std::vector<std::string> const& rows) {
  ImageView<uint8> p = pattern(rows);
  ImageView<PixelMask<uint8>> m(p.cols(), p.rows());
  for (int32 y = 0; y < p.rows(); ++y)
    for (int32 x = 0; x < p.cols(); ++x)
      m(x, y) = PixelMask<uint8>::with_validity(p(x, y), p(x, y) != 0);
  return m;
}

TEST(Algorithms, BlobIndexThreeBlobs) {
  auto m = mask_of({"##..#",
                    "#...#",
                    "..#..",
                    ".###.",
                    "#...."});
  uint32 n = 0;
  ImageView<uint32> b = blob_index(m, 4, &n);
  EXPECT_EQ(n, 4u);
  EXPECT_EQ(as_rows(b), (std::vector<std::vector<uint32>>{{1, 1, 0, 0, 2},
                                                          {1, 0, 0, 0, 2},
                                                          {0, 0, 3, 0, 0},
                                                          {0, 3, 3, 3, 0},
                                                          {4, 0, 0, 0, 0}}));
  // 8-connected: the corner pixel (0, 4) touches (1, 3) diagonally and joins blob 3.
  b = blob_index(m, 8, &n);
  EXPECT_EQ(n, 3u);
  EXPECT_EQ(as_rows(b), (std::vector<std::vector<uint32>>{{1, 1, 0, 0, 2},
                                                          {1, 0, 0, 0, 2},
                                                          {0, 0, 3, 0, 0},
                                                          {0, 3, 3, 3, 0},
                                                          {3, 0, 0, 0, 0}}));
  EXPECT_THROW(blob_index(m, 6), ArgumentErr);
}

TEST(Algorithms, BlobIndexMergesUShapesInRasterOrder) {
  // Two arms that meet only at the bottom, and a blob whose first pixel comes later.
  auto m = mask_of({"#.#.#",
                    "#.#.#",
                    "###.#",
                    "....#"});
  uint32 n = 0;
  ImageView<uint32> b = blob_index(m, 4, &n);
  EXPECT_EQ(n, 2u);
  EXPECT_EQ(as_rows(b), (std::vector<std::vector<uint32>>{{1, 0, 1, 0, 2},
                                                          {1, 0, 1, 0, 2},
                                                          {1, 1, 1, 0, 2},
                                                          {0, 0, 0, 0, 2}}));
  // A staircase that needs chained unions: one blob.
  auto stairs = mask_of({"...#", "..##", ".##.", "##..", "#..#"});
  b = blob_index(stairs, 4, &n);
  EXPECT_EQ(n, 2u);
  EXPECT_EQ(b(0, 4), 1u);
  EXPECT_EQ(b(3, 0), 1u);
  EXPECT_EQ(b(3, 4), 2u);
}

TEST(Algorithms, BlobIndexEdgeCases) {
  uint32 n = 99;
  EXPECT_EQ(blob_index(ImageView<PixelMask<float>>(), 4, &n).cols(), 0);
  EXPECT_EQ(n, 0u);
  ImageView<PixelMask<float>> one(1, 1);
  EXPECT_EQ(blob_index(one, 4, &n)(0, 0), 0u);
  EXPECT_EQ(n, 0u);
  one(0, 0).validate();
  EXPECT_EQ(blob_index(one, 8, &n)(0, 0), 1u);
  EXPECT_EQ(n, 1u);
  ImageView<PixelMask<float>> all(6, 5);
  for (uint32 v : blob_index(all)) EXPECT_EQ(v, 0u);
  fill(all, PixelMask<float>(2.0f));
  for (uint32 v : blob_index(all)) EXPECT_EQ(v, 1u);
  // An unmasked image is all valid: one blob.
  for (uint32 v : blob_index(ImageView<float>(3, 2))) EXPECT_EQ(v, 1u);
  // Checkerboard: 4-connected every pixel is its own blob, 8-connected one blob.
  ImageView<PixelMask<float>> chk(5, 4);
  for (int32 y = 0; y < 4; ++y)
    for (int32 x = 0; x < 5; ++x)
      if ((x + y) % 2 == 0) chk(x, y).validate();
  blob_index(chk, 4, &n);
  EXPECT_EQ(n, 10u);
  blob_index(chk, 8, &n);
  EXPECT_EQ(n, 1u);
}

TEST(Algorithms, BoundingBoxes) {
  ImageView<float> im(10, 7);
  EXPECT_EQ(bounding_box(im), BBox2i(0, 0, 10, 7));
  EXPECT_TRUE(nonzero_data_bounding_box(im).empty());
  im(3, 2) = 1;
  EXPECT_EQ(nonzero_data_bounding_box(im), BBox2i(3, 2, 1, 1));
  im(8, 5) = -2;
  EXPECT_EQ(nonzero_data_bounding_box(im), BBox2i(3, 2, 6, 4));
  im(0, 6) = 0.5f;
  EXPECT_EQ(nonzero_data_bounding_box(im), BBox2i(0, 2, 9, 5));
  EXPECT_TRUE(nonzero_data_bounding_box(ImageView<float>()).empty());
  // Masked: invalid pixels are not data.
  ImageView<PixelMask<float>> m(4, 4);
  m(1, 1) = PixelMask<float>(3.0f);
  m(3, 3) = PixelMask<float>::with_validity(3.0f, false);
  EXPECT_EQ(nonzero_data_bounding_box(m), BBox2i(1, 1, 1, 1));
  // Lazy views work too.
  EXPECT_EQ(nonzero_data_bounding_box(threshold(im, 0.75)), BBox2i(3, 2, 1, 1));
}

TEST(Algorithms, ImageBlocksTile10x7By4x3) {
  ImageView<float> im(10, 7);
  std::vector<BBox2i> const blocks = image_blocks(im, 4, 3);
  std::vector<BBox2i> const expected = {
      BBox2i(0, 0, 4, 3), BBox2i(4, 0, 4, 3), BBox2i(8, 0, 2, 3),
      BBox2i(0, 3, 4, 3), BBox2i(4, 3, 4, 3), BBox2i(8, 3, 2, 3),
      BBox2i(0, 6, 4, 1), BBox2i(4, 6, 4, 1), BBox2i(8, 6, 2, 1)};
  EXPECT_EQ(blocks, expected);
  EXPECT_EQ(image_blocks(im, 10, 7), std::vector<BBox2i>{BBox2i(0, 0, 10, 7)});
  EXPECT_EQ(image_blocks(im, 100, 100), std::vector<BBox2i>{BBox2i(0, 0, 10, 7)});
  EXPECT_EQ(image_blocks(im, 1, 1).size(), 70u);
  EXPECT_TRUE(image_blocks(ImageView<float>(), 4, 4).empty());
  EXPECT_THROW(image_blocks(im, 0, 3), ArgumentErr);
  EXPECT_THROW(image_blocks(im, 4, -1), ArgumentErr);
}

TEST(Algorithms, MaskPropagatesThroughPixelMath) {
  ImageView<PixelMask<float>> a(2, 1), b(2, 1);
  a(0, 0) = PixelMask<float>(1.0f);
  a(1, 0) = PixelMask<float>(2.0f);
  b(0, 0) = PixelMask<float>(10.0f);
  b(1, 0) = PixelMask<float>::with_validity(20.0f, false);
  ImageView<PixelMask<float>> sum = binary_per_pixel_filter(a, b, std::plus<>());
  EXPECT_EQ(sum(0, 0), PixelMask<float>(11.0f));
  EXPECT_FALSE(sum(1, 0).valid()) << "invalid spreads through arithmetic";
  ImageView<PixelMask<float>> scaled =
      clamp(per_pixel_filter(sum, [](PixelMask<float> const& p) { return p * 0.05f; }));
  EXPECT_FLOAT_EQ(scaled(0, 0).child(), 0.55f);
  EXPECT_TRUE(scaled(0, 0).valid());
  EXPECT_FALSE(scaled(1, 0).valid());
  EXPECT_EQ(blob_index(sum)(1, 0), 0u);
}

TEST(Algorithms, FillThroughSelectChannelAndCropFromManipulation) {
  ImageView<PixelRGBA<float>> rgba(4, 3);
  fill(rgba, PixelRGBA<float>(0.5f, 0.25f, 0.125f, 0.0f));
  fill(select_channel(rgba, 3), 1.0);  // the documented idiom: make the image opaque
  for (auto const& p : rgba) EXPECT_EQ(p, PixelRGBA<float>(0.5f, 0.25f, 0.125f, 1.0f));
  ImageView<uint8> g(5, 5);
  fill(crop(g, 1, 1, 3, 2), 9);
  EXPECT_EQ(nonzero_data_bounding_box(g), BBox2i(1, 1, 3, 2));
}

TEST(Algorithms, CopyOfFlipVerticalIsTheSafeSelfAssignment) {
  ImageView<float> im = ramp(3, 5);
  im = copy(flip_vertical(im));
  for (int32 y = 0; y < 5; ++y)
    for (int32 x = 0; x < 3; ++x) EXPECT_EQ(im(x, y), float((4 - y) * 3 + x));
}

/// Reference labelling by breadth-first flood fill in raster order.
ImageView<uint32> flood_labels(ImageView<PixelMask<uint8>> const& m, int connectivity, uint32& n) {
  ImageView<uint32> out(m.cols(), m.rows());
  n = 0;
  for (int32 y = 0; y < m.rows(); ++y)
    for (int32 x = 0; x < m.cols(); ++x) {
      if (!m(x, y).valid() || out(x, y)) continue;
      out(x, y) = ++n;
      std::queue<std::pair<int32, int32>> q;
      q.push({x, y});
      while (!q.empty()) {
        auto [cx, cy] = q.front();
        q.pop();
        for (int32 dy = -1; dy <= 1; ++dy)
          for (int32 dx = -1; dx <= 1; ++dx) {
            if ((dx == 0 && dy == 0) || (connectivity == 4 && dx != 0 && dy != 0)) continue;
            int32 const nx = cx + dx, ny = cy + dy;
            if (nx < 0 || ny < 0 || nx >= m.cols() || ny >= m.rows()) continue;
            if (!m(nx, ny).valid() || out(nx, ny)) continue;
            out(nx, ny) = n;
            q.push({nx, ny});
          }
      }
    }
  return out;
}

TEST(Algorithms, RandomImagesAgainstReferenceImplementations) {
  uint32 s = 987654321u;
  auto next = [&]() {
    s = s * 1664525u + 1013904223u;
    return s >> 8;
  };
  for (int trial = 0; trial < 300; ++trial) {
    int32 const cols = int32(next() % 10), rows = int32(next() % 10);
    uint32 const density = next() % 100;
    ImageView<PixelMask<uint8>> m(cols, rows);
    for (auto& p : m) {
      uint8 const v = uint8(next() % 3);
      p = PixelMask<uint8>::with_validity(v, next() % 100 < density);
    }
    for (int connectivity : {4, 8}) {
      uint32 n = 0, n_ref = 0;
      ImageView<uint32> b = blob_index(m, connectivity, &n);
      ImageView<uint32> ref = flood_labels(m, connectivity, n_ref);
      ASSERT_EQ(n, n_ref) << cols << "x" << rows << " trial " << trial;
      ASSERT_EQ(as_rows(b), as_rows(ref)) << cols << "x" << rows << " trial " << trial;
    }
    ImageView<int32> g = grassfire(m);
    BBox2i box;
    for (int32 y = 0; y < rows; ++y)
      for (int32 x = 0; x < cols; ++x) {
        bool const zero = !m(x, y).valid() || m(x, y).child() == 0;
        if (!zero) box.grow(math::Vector2i(x, y));
        int32 best = zero ? 0 : std::min({x + 1, y + 1, cols - x, rows - y});
        for (int32 j = 0; j < rows; ++j)
          for (int32 i = 0; i < cols; ++i)
            if (!m(i, j).valid() || m(i, j).child() == 0)
              best = std::min(best, std::abs(i - x) + std::abs(j - y));
        ASSERT_EQ(g(x, y), best) << cols << "x" << rows << " at " << x << "," << y;
      }
    ASSERT_EQ(nonzero_data_bounding_box(m), box) << cols << "x" << rows;
  }
}

TEST(Algorithms, DegenerateSizes) {
  for (auto [c, r] : {std::pair{0, 0}, std::pair{0, 5}, std::pair{5, 0}}) {
    ImageView<PixelMask<float>> m(c, r);
    uint32 n = 7;
    ImageView<uint32> b = blob_index(m, 8, &n);
    EXPECT_EQ(b.cols(), c);
    EXPECT_EQ(b.rows(), r);
    EXPECT_EQ(n, 0u);
    ImageView<int32> g = grassfire(m);
    EXPECT_EQ(g.cols(), c);
    EXPECT_EQ(g.rows(), r);
    EXPECT_TRUE(nonzero_data_bounding_box(m).empty());
    EXPECT_TRUE(image_blocks(m, 2, 2).empty());
    EXPECT_EQ(copy(m).cols(), c);
    fill(m, PixelMask<float>(1.0f));  // nothing to do, nothing to break
    EXPECT_EQ(count_valid_pixels(m), 0u);
  }
}

} // namespace
