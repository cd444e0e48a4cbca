// Tests of <vw/Image/ImageViewBase.h>: table 14.1's STL iterator (begin(), end(), iterator)
// on every family of view, and the STL algorithms over it.
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/Filter.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewRef.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Image/Transform.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <numeric>
#include <type_traits>
#include <vector>

namespace {
using namespace vw;

/// cols x rows (x planes) with pixel (x, y, p) = 100 p + 10 y + x.
ImageView<float> numbered(int32 cols, int32 rows, int32 planes = 1) {
  ImageView<float> im(cols, rows, planes);
  for (int32 p = 0; p < planes; ++p)
    for (int32 y = 0; y < rows; ++y)
      for (int32 x = 0; x < cols; ++x) im(x, y, p) = float(100 * p + 10 * y + x);
  return im;
}

/// The pixels of v in table 14.1's order, read through operator().
template <class V> std::vector<float> by_position(V const& v) {
  std::vector<float> out;
  for (int32 p = 0; p < v.planes(); ++p)
    for (int32 y = 0; y < v.rows(); ++y)
      for (int32 x = 0; x < v.cols(); ++x) out.push_back(float(v(x, y, p)));
  return out;
}

/// Checks that iterating v visits every pixel once in order, and that the algorithms work.
template <class V> void check_iteration(V const& v, char const* what) {
  SCOPED_TRACE(what);
  static_assert(std::is_same_v<decltype(v.begin()), typename V::iterator>);
  std::vector<float> const want = by_position(v);
  std::vector<float> got;
  for (auto it = v.begin(); it != v.end(); ++it) got.push_back(float(*it));
  EXPECT_EQ(got, want);
  ASSERT_EQ(std::distance(v.begin(), v.end()), std::ptrdiff_t(want.size()));
  // accumulate, count_if, max_element, copy into an ImageView's iterator.
  double const sum = std::accumulate(v.begin(), v.end(), 0.0);
  EXPECT_DOUBLE_EQ(sum, std::accumulate(want.begin(), want.end(), 0.0));
  auto const big = [](auto const& px) { return float(px) > 20.0f; };
  EXPECT_EQ(std::count_if(v.begin(), v.end(), big), std::count_if(want.begin(), want.end(), big));
  if (!want.empty()) {
    auto const m = std::max_element(v.begin(), v.end());
    EXPECT_EQ(float(*m), *std::max_element(want.begin(), want.end()));
    EXPECT_EQ(m - v.begin(), std::max_element(want.begin(), want.end()) - want.begin());
  }
  ImageView<float> dest(v.cols(), v.rows(), v.planes());
  std::copy(v.begin(), v.end(), dest.begin());
  EXPECT_EQ(by_position(dest), want);
  // Random access agrees with stepping.
  if (want.size() > 5) {
    auto it = v.begin() + 5;
    EXPECT_EQ(float(*it), want[5]);
    EXPECT_EQ(float(v.begin()[3]), want[3]);
    EXPECT_EQ(float(*(it - 2)), want[3]);
    --it;
    EXPECT_EQ(float(*it), want[4]);
    EXPECT_EQ(float(*(v.end() - 1)), want.back());
    EXPECT_LT(v.begin(), it);
  }
}

TEST(ImageViewIterator, EveryFamilyOfView) {
  ImageView<float> im = numbered(6, 4);
  check_iteration(im, "ImageView");
  check_iteration(crop(im, 1, 1, 3, 2), "crop of memory (strided)");
  check_iteration(transpose(im), "transpose of memory (strided)");
  check_iteration(subsample(im, 2), "subsample of memory (strided)");
  check_iteration(flip_horizontal(im), "flip of memory (negative stride)");
  auto lazy = im + 1.0f;
  check_iteration(lazy, "per-pixel view");
  check_iteration(crop(lazy, 2, 1, 3, 3), "lazy crop");
  check_iteration(transpose(lazy), "lazy transpose");
  check_iteration(per_pixel_filter(im, [](float v) { return 2 * v; }), "per_pixel_filter");
  check_iteration(gaussian_filter(im, 1.0), "separable filter");
  check_iteration(laplacian_filter(im), "2-D filter");
  check_iteration(transform(im, TranslateTransform(0.5, -1.0)), "transform");
  check_iteration(ImageViewRef<float>(lazy), "ImageViewRef");
  check_iteration(numbered(3, 2, 3), "planes");
  check_iteration(select_plane(numbered(3, 2, 3), 1), "select_plane");
  check_iteration(ImageView<float>(), "empty");
  check_iteration(crop(lazy, 0, 0, 0, 3), "empty lazy");
}

TEST(ImageViewIterator, WritableViewsAreWrittenThroughTheirIterators) {
  ImageView<float> im = numbered(5, 4);
  auto window = crop(im, 1, 1, 3, 2);
  static_assert(std::is_same_v<decltype(*window.begin()), float&>);
  std::fill(window.begin(), window.end(), -1.0f);
  EXPECT_EQ(std::count(im.begin(), im.end(), -1.0f), 6);
  EXPECT_EQ(im(1, 1), -1.0f);
  EXPECT_EQ(im(3, 2), -1.0f);
  EXPECT_EQ(im(4, 2), 24.0f);
  // Through a transpose, and a lazy crop of memory.
  auto t = transpose(im);
  *(t.begin() + 1) = 7.0f;  // t(1, 0) is im(0, 1)
  EXPECT_EQ(im(0, 1), 7.0f);
  CropView<ImageView<float>> lazy_window(im, BBox2i(0, 3, 5, 1));
  std::iota(lazy_window.begin(), lazy_window.end(), 50.0f);
  EXPECT_EQ(im(0, 3), 50.0f);
  EXPECT_EQ(im(4, 3), 54.0f);
  // std::sort over a strided view sorts its pixels in place.
  auto row = select_row(im, 0);
  std::sort(row.begin(), row.end(), std::greater<float>());
  EXPECT_EQ(im(0, 0), 4.0f);
  EXPECT_EQ(im(4, 0), 0.0f);
}

TEST(ImageViewIterator, LazyViewsYieldValues) {
  ImageView<float> im = numbered(3, 3);
  auto lazy = im * 2.0f;
  using It = decltype(lazy.begin());
  static_assert(std::is_same_v<std::iter_reference_t<It>, float>);
  static_assert(std::random_access_iterator<It>);
  static_assert(std::random_access_iterator<decltype(crop(im, 0, 0, 1, 1).begin())>);
  auto const it = lazy.begin() + 4;
  EXPECT_EQ(it.x(), 1);
  EXPECT_EQ(it.y(), 1);
  EXPECT_EQ(*it, 22.0f);
}

} // namespace

TEST(ImageViewBase, ChannelsCountsThePixelsChannelsOnEveryView) {
  ImageView<PixelRGB<float>> rgb(3, 2);
  ImageView<PixelMask<Vector2f>> disparity(3, 2);
  ImageView<float> gray(3, 2, 4);
  EXPECT_EQ(rgb.channels(), 3);
  EXPECT_EQ(disparity.channels(), 3);  // dx, dy and the validity
  EXPECT_EQ(gray.channels(), 1);      // planes are not channels
  EXPECT_EQ((rgb * 2.0f).channels(), 3);
  EXPECT_EQ(crop(disparity, 1, 0, 2, 2).channels(), 3);
  EXPECT_EQ(ImageViewRef<PixelRGB<float>>(rgb).channels(), 3);
  EXPECT_EQ(gaussian_filter(gray, 1.0).channels(), 1);
}
