// Tests of <vw/Image/EdgeExtension.h>: the index maps of every mode (known answers), the
// extended view read pixel by pixel, by rows and by prerasterize over regions anywhere in
// the plane (all three must agree), crops of it, lazy children and empty images.
#include <vw/Image/EdgeExtension.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Image/Rasterize.h>

#include <gtest/gtest.h>

#include <numeric>
#include <random>
#include <vector>

namespace {
using namespace vw;

template <class EdgeT> std::vector<int32> mapped(int32 from, int32 to, int32 n) {
  std::vector<int32> v;
  for (int32 i = from; i < to; ++i) v.push_back(EdgeT::map(i, n));
  return v;
}

TEST(EdgeExtension, IndexMapsOfEveryModeOnAFourPixelRow) {
  using V = std::vector<int32>;
  EXPECT_EQ(mapped<ConstantEdgeExtension>(-2, 6, 4), (V{0, 0, 0, 1, 2, 3, 3, 3}));
  EXPECT_EQ(mapped<ZeroEdgeExtension>(-2, 6, 4), (V{-1, -1, 0, 1, 2, 3, -1, -1}));
  EXPECT_EQ(mapped<ReflectEdgeExtension>(-2, 6, 4), (V{2, 1, 0, 1, 2, 3, 2, 1}));
  EXPECT_EQ(mapped<SymmetricEdgeExtension>(-2, 6, 4), (V{1, 0, 0, 1, 2, 3, 3, 2}));
  EXPECT_EQ(mapped<PeriodicEdgeExtension>(-2, 6, 4), (V{2, 3, 0, 1, 2, 3, 0, 1}));
}

TEST(EdgeExtension, IndexMapsFarOutsideAndOnOnePixel) {
  using V = std::vector<int32>;
  // Reflection has period 2n - 2, symmetric 2n, periodic n.
  EXPECT_EQ(mapped<ReflectEdgeExtension>(-9, -3, 4), (V{3, 2, 1, 0, 1, 2}));
  EXPECT_EQ(ReflectEdgeExtension::map(1000003, 4), ReflectEdgeExtension::map(1000003 % 6, 4));
  EXPECT_EQ(mapped<SymmetricEdgeExtension>(-9, -4, 4), (V{0, 0, 1, 2, 3}));
  EXPECT_EQ(PeriodicEdgeExtension::map(-1000001, 4), 3);
  for (int32 i : {-5, -1, 0, 1, 7}) {
    EXPECT_EQ(ReflectEdgeExtension::map(i, 1), 0);
    EXPECT_EQ(SymmetricEdgeExtension::map(i, 1), 0);
    EXPECT_EQ(PeriodicEdgeExtension::map(i, 1), 0);
    EXPECT_EQ(ConstantEdgeExtension::map(i, 1), 0);
  }
  // No overflow near the int32 limits.
  EXPECT_EQ(ReflectEdgeExtension::map(std::numeric_limits<int32>::min(), 3) >= 0, true);
  EXPECT_EQ(SymmetricEdgeExtension::map(std::numeric_limits<int32>::max(), 3) < 3, true);
}

ImageView<float> ramp(int32 cols, int32 rows, int32 planes = 1) {
  ImageView<float> im(cols, rows, planes);
  std::iota(im.begin(), im.end(), 0.0f);
  return im;
}

template <class EdgeT> float expected(ImageView<float> const& im, int32 x, int32 y, int32 p) {
  int32 const cx = EdgeT::map(x, im.cols()), cy = EdgeT::map(y, im.rows());
  return (cx < 0 || cy < 0) ? 0.0f : im(cx, cy, p);
}

template <class EdgeT> void check_everywhere(ImageView<float> const& im) {
  auto ext = edge_extend(im, EdgeT());
  EXPECT_EQ(ext.cols(), im.cols());
  EXPECT_EQ(ext.rows(), im.rows());
  std::mt19937 rng(5);
  std::uniform_int_distribution<int32> pos(-3 * im.cols(), 3 * im.cols()), size(0, 2 * im.cols() + 3);
  for (int rep = 0; rep < 60; ++rep) {
    BBox2i const box(pos(rng), pos(rng), size(rng), size(rng));
    ImageView<float> out = crop(ext, box);  // through prerasterize
    for (int32 p = 0; p < im.planes(); ++p)
      for (int32 y = 0; y < box.height(); ++y) {
        auto const r = ext.row(box.min().y() + y, p);
        for (int32 x = 0; x < box.width(); ++x) {
          float const want = expected<EdgeT>(im, box.min().x() + x, box.min().y() + y, p);
          ASSERT_EQ(out(x, y, p), want) << box << " at " << x << "," << y;
          ASSERT_EQ(ext(box.min().x() + x, box.min().y() + y, p), want);
          ASSERT_EQ(r[box.min().x() + x], want);
        }
      }
  }
}

TEST(EdgeExtension, EveryModeAgreesWithItsIndexMapAnywhereInThePlane) {
  for (auto const& im : {ramp(7, 5), ramp(1, 1), ramp(2, 9, 2)}) {
    check_everywhere<ConstantEdgeExtension>(im);
    check_everywhere<ZeroEdgeExtension>(im);
    check_everywhere<ReflectEdgeExtension>(im);
    check_everywhere<SymmetricEdgeExtension>(im);
    check_everywhere<PeriodicEdgeExtension>(im);
  }
}

TEST(EdgeExtension, AWindowOfTheExtendedPlane) {
  ImageView<float> const im = ramp(3, 2);  // 0 1 2 / 3 4 5
  ImageView<float> framed = edge_extend(im, -1, -1, 5, 4, ConstantEdgeExtension());
  float const want[4][5] = {{0, 0, 1, 2, 2}, {0, 0, 1, 2, 2}, {3, 3, 4, 5, 5}, {3, 3, 4, 5, 5}};
  for (int32 y = 0; y < 4; ++y)
    for (int32 x = 0; x < 5; ++x) EXPECT_EQ(framed(x, y), want[y][x]) << x << "," << y;
  ImageView<float> zero = edge_extend(im, BBox2i(-1, 0, 5, 2), ZeroEdgeExtension());
  EXPECT_EQ(zero(0, 0), 0.0f);
  EXPECT_EQ(zero(1, 1), 3.0f);
  EXPECT_EQ(zero(4, 1), 0.0f);
}

TEST(EdgeExtension, LazyChildrenAndColourPixels) {
  ImageView<PixelRGB<float>> rgb(4, 3);
  for (int32 y = 0; y < 3; ++y)
    for (int32 x = 0; x < 4; ++x) rgb(x, y) = PixelRGB<float>(float(x), float(y), 1.0f);
  auto ext = edge_extend(rgb * 2.0f, PeriodicEdgeExtension());
  ImageView<PixelRGB<float>> out = crop(ext, -4, -3, 12, 9);
  for (int32 y = 0; y < 9; ++y)
    for (int32 x = 0; x < 12; ++x) {
      ASSERT_EQ(out(x, y).r(), 2.0f * float(x % 4));
      ASSERT_EQ(out(x, y).g(), 2.0f * float(y % 3));
      ASSERT_EQ(out(x, y).b(), 2.0f);
    }
}

TEST(EdgeExtension, TiledRasterizationEqualsWhole) {
  ImageView<float> const im = ramp(37, 23);
  auto ext = edge_extend(im, -20, -10, 80, 45, ReflectEdgeExtension());
  ImageView<float> whole = ext;
  ImageView<float> tiled(80, 45);
  RasterizeOptions options;
  options.tile_size = Vector2i(0, 4);
  options.num_threads = 3;
  rasterize(ext, tiled, options);
  for (int32 y = 0; y < 45; ++y)
    for (int32 x = 0; x < 80; ++x) ASSERT_EQ(whole(x, y), tiled(x, y));
}

TEST(EdgeExtension, EmptyImages) {
  ImageView<float> const empty;
  EXPECT_THROW(edge_extend(empty, 0, 0, 3, 3, ConstantEdgeExtension()), ArgumentErr);
  EXPECT_THROW(edge_extend(empty, 0, 0, 3, 3, PeriodicEdgeExtension()), ArgumentErr);
  ImageView<float> zeros = edge_extend(empty, 0, 0, 3, 2, ZeroEdgeExtension());
  for (float v : zeros) EXPECT_EQ(v, 0.0f);
  EXPECT_THROW(edge_extend(ramp(2, 2), 0, 0, -1, 2, ZeroEdgeExtension()), ArgumentErr);
}

} // namespace
