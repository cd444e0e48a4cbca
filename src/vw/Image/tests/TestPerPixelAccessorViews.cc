#include <vw/Image/PerPixelAccessorViews.h>

#include <vw/Image/EdgeExtension.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/Rasterize.h>

#include "ViewTestSupport.h"

#include <gtest/gtest.h>

using namespace vw;

namespace {

/// The sum of the 3x3 square around the pixel.
struct Sum3x3 {
  BBox2i work_area() const { return BBox2i(-1, -1, 3, 3); }
  template <class AccT> float operator()(AccT acc) const {
    float s = 0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) s += *AccT(acc).advance(dx, dy);
    return s;
  }
};

/// An asymmetric work area: pixel (x, y) is 100 * im(x - 2, y) + 10 * im(x, y) + im(x, y + 1).
struct LeftAndBelow {
  BBox2i work_area() const { return BBox2i(-2, 0, 3, 2); }
  template <class AccT> float operator()(AccT acc) const {
    float const left = *AccT(acc).advance(-2, 0), here = *acc, below = *AccT(acc).advance(0, 1);
    return 100 * left + 10 * here + below;
  }
};

struct Empty {
  BBox2i work_area() const { return BBox2i(); }
  template <class AccT> float operator()(AccT acc) const { return *acc; }
};

using AccView = UnaryPerPixelAccessorView<ImageView<float>, Sum3x3>;
static_assert(HasSourceBBox<AccView> && !HasStrides_v<AccView> && !HasRawRows_v<AccView>);
static_assert(std::is_same_v<AccView::prerasterize_type, prerasterize_t<AccView>>);
static_assert(std::is_same_v<PixelIndexView::prerasterize_type, prerasterize_t<PixelIndexView>>);
static_assert(std::is_same_v<AccView::pixel_type, float> && std::is_same_v<PixelIndexView::pixel_type, Vector2>);

}  // namespace

TEST(PerPixelAccessorView, SumsTheWorkAreaWithTheEdgeExtension) {
  ImageView<float> im(4, 3);  // 0 1 2 3 / 4 5 6 7 / 8 9 10 11
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) im(x, y) = float(4 * y + x);
  ImageView<float> const s = per_pixel_accessor_filter(edge_extend(im, ZeroEdgeExtension()), Sum3x3());
  EXPECT_EQ(s(1, 1), 0 + 1 + 2 + 4 + 5 + 6 + 8 + 9 + 10);
  EXPECT_EQ(s(0, 0), 0 + 1 + 4 + 5);
  EXPECT_EQ(s(3, 2), 6 + 7 + 10 + 11);
  auto const lazy = per_pixel_accessor_filter(edge_extend(im, ZeroEdgeExtension()), Sum3x3());
  EXPECT_EQ(lazy(2, 1), 1 + 2 + 3 + 5 + 6 + 7 + 9 + 10 + 11);  // operator(), no rasterization
  EXPECT_EQ(lazy.source_bbox(BBox2i(1, 1, 2, 1)), BBox2i(0, 0, 4, 3));
}

TEST(PerPixelAccessorView, AsymmetricWorkAreaOverMemoryAndLazyChildren) {
  ImageView<float> const im = test::ramp(9, 6);
  auto const over_memory = per_pixel_accessor_filter(crop(im, 0, 0, 9, 6), LeftAndBelow());
  EXPECT_EQ(over_memory.source_bbox(BBox2i(2, 0, 7, 5)), BBox2i(0, 0, 9, 6));
  ImageView<float> const want = crop(over_memory, 2, 0, 7, 5);
  EXPECT_EQ(want(0, 0), 100 * im(0, 0) + 10 * im(2, 0) + im(2, 1));
  EXPECT_EQ(want(6, 4), 100 * im(6, 4) + 10 * im(8, 4) + im(8, 5));
  // A lazy child gives the same pixels: it is rasterized over the tile's work area first.
  auto const over_lazy = per_pixel_accessor_filter(im * 1.0f, LeftAndBelow());
  ImageView<float> const got = crop(over_lazy, 2, 0, 7, 5);
  EXPECT_TRUE(test::same(got, want));
}

TEST(PerPixelAccessorView, SourceBBoxIsWhatItReads) {
  ImageView<float> const im = test::random_image(23, 17, 5);
  auto zero = [](auto const& c) { return per_pixel_accessor_filter(edge_extend(c, ZeroEdgeExtension()), Sum3x3()); };
  for (BBox2i const& out : test::source_bbox_regions(23, 17)) test::expect_source_bbox_right(im, zero, out, false);
  auto plain = [](auto const& c) { return per_pixel_accessor_filter(c, LeftAndBelow()); };
  for (BBox2i const& out : {BBox2i(2, 0, 5, 4), BBox2i(10, 7, 1, 1), BBox2i(2, 0, 21, 16)})
    test::expect_source_bbox_right(im, plain, out, true);
}

TEST(PerPixelAccessorView, AnyTilingAndThreadCountGivesThePixelsOfOperator) {
  ImageView<float> const im = test::random_image(61, 47, 9);
  auto const view = per_pixel_accessor_filter(edge_extend(transpose(im) * 2.0f, ConstantEdgeExtension()), Sum3x3());
  for (Vector2i const& block : test::block_sizes())
    for (int threads : {1, 2}) {
      ImageView<float> out(view.cols(), view.rows());
      rasterize(view, out, RasterizeOptions{threads, block, nullptr});
      for (int y = 0; y < out.rows(); ++y)
        for (int x = 0; x < out.cols(); ++x) ASSERT_EQ(out(x, y), view(x, y)) << x << "," << y << " " << block;
    }
}

TEST(PerPixelAccessorView, AssigningIntoItsInputGivesTheFreshResult) {
  ImageView<float> im = test::random_image(40, 30, 2);
  ImageView<float> const fresh = per_pixel_accessor_filter(edge_extend(im, ZeroEdgeExtension()), Sum3x3());
  im = per_pixel_accessor_filter(edge_extend(im, ZeroEdgeExtension()), Sum3x3());
  EXPECT_TRUE(test::same(im, fresh));
}

TEST(PerPixelAccessorView, BadWorkAreas) {
  ImageView<float> im(5, 5);
  EXPECT_THROW(per_pixel_accessor_filter(im, Empty()), ArgumentErr);
  // Memory read outside its bounds without an edge extension: a clear error, no overrun.
  ImageView<float> out;
  EXPECT_THROW(out = per_pixel_accessor_filter(im, Sum3x3()), ArgumentErr);
}

TEST(PixelIndexView, PixelsAreTheirPositions) {
  ImageView<float> im(5, 3, 2);
  PixelIndexView const index(im);
  EXPECT_EQ(index.cols(), 5);
  EXPECT_EQ(index.rows(), 3);
  EXPECT_EQ(index.planes(), 2);
  EXPECT_EQ(index(4, 2, 1), Vector2(4, 2));
  ImageView<Vector2> const all = PixelIndexView(7, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 7; ++x) ASSERT_EQ(all(x, y), Vector2(x, y));
  // Beside an image: the position plus a per-pixel offset, as transform_disparities does.
  ImageView<Vector2> offsets(7, 4);
  offsets(3, 2) = Vector2(0.5, -1);
  ImageView<Vector2> const moved =
      binary_per_pixel_filter(PixelIndexView(offsets), offsets, [](Vector2 p, Vector2 d) { return p + d; });
  EXPECT_EQ(moved(3, 2), Vector2(3.5, 1));
  EXPECT_EQ(moved(6, 3), Vector2(6, 3));
  EXPECT_THROW(PixelIndexView(-1, 2), ArgumentErr);
}
