// Tests of <vw/Image/ImageViewRef.h>.
#include <vw/Image/ImageViewRef.h>
#include <vw/Image/Filter.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Interpolation.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/Transform.h>

#include <gtest/gtest.h>

#include "ViewTestSupport.h"

#include <atomic>
#include <mutex>
#include <vector>
#include <stdexcept>
#include <cmath>
#include <numeric>

namespace {
using namespace vw;
using test::ramp;


static_assert(ImageViewConcept<ImageViewRef<float>>);
static_assert(!WritableView<ImageViewRef<float>>);
static_assert(std::is_convertible_v<ImageView<float>, ImageViewRef<float>>);
static_assert(std::is_convertible_v<ImageView<float>, ImageViewRef<double>>);

template <class A, class B> void expect_equal_everywhere(A const& a, B const& b) {
  ASSERT_EQ(a.cols(), b.cols());
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.planes(), b.planes());
  for (int32 p = 0; p < a.planes(); ++p)
    for (int32 y = 0; y < a.rows(); ++y) {
      auto ra = a.row(y, p);
      for (int32 x = 0; x < a.cols(); ++x) {
        ASSERT_EQ(a(x, y, p), b(x, y, p)) << x << "," << y << "," << p;
        ASSERT_EQ(ra[x], b(x, y, p)) << x << "," << y << "," << p;
      }
    }
}

TEST(ImageViewRef, EqualsTheWrappedViewEverywhere) {
  ImageView<float> a = ramp(137, 53, 2);
  auto v = per_pixel_filter(a, [](float x) { return std::sqrt(x) + 0.5f; });
  ImageViewRef<float> r = v;
  EXPECT_EQ(r.cols(), 137);
  EXPECT_EQ(r.rows(), 53);
  EXPECT_EQ(r.planes(), 2);
  expect_equal_everywhere(r, v);
  ASSERT_NE(r.target<decltype(v)>(), nullptr);
  EXPECT_EQ(r.target<ImageView<float>>(), nullptr);
  // Converting pixel type.
  ImageViewRef<double> rd = a;
  EXPECT_EQ(rd(5, 6, 1), double(a(5, 6, 1)));
  // A ref of a ref.
  ImageViewRef<float> rr = r;
  expect_equal_everywhere(rr, v);
  ImageViewRef<double> rdr = r;
  EXPECT_EQ(rdr(100, 50, 1), double(v(100, 50, 1)));
}

TEST(ImageViewRef, RowReadsBackwardsAndAcrossChunks) {
  ImageView<float> a = ramp(300, 3);
  ImageViewRef<float> r = a;
  auto row = r.row(1);
  for (int32 x = 299; x >= 0; --x) ASSERT_EQ(row[x], a(x, 1));
  for (int32 x = 0; x < 300; x += 37) ASSERT_EQ(row[x], a(x, 1));
}

TEST(ImageViewRef, DefaultIsEmptyAndCopiesAreShallow) {
  ImageViewRef<float> e;
  EXPECT_EQ(e.cols(), 0);
  EXPECT_EQ(e.rows(), 0);
  ImageView<float> out = e;
  EXPECT_EQ(out.cols(), 0);
  ImageView<float> a = ramp(4, 4);
  ImageViewRef<float> r = a;
  a(1, 1) = 99;  // the ref holds a shallow copy of the ImageView
  EXPECT_EQ(r(1, 1), 99);
  ImageViewRef<float> s = r;
  EXPECT_EQ(&s.interface(), &r.interface());
}

TEST(ImageViewRef, TiledEqualsWholeForAnyTiling) {
  ImageView<float> a = ramp(211, 97);
  ImageViewRef<float> r = per_pixel_filter(a, [](float x) { return x * 0.25f - 3; });
  ImageView<float> whole(211, 97);
  rasterize(r, whole, {1, Vector2i(r.cols(), r.rows())});  // one tile, serially
  expect_equal_everywhere(whole, r);
  for (int threads : {1, 2, 4})
    for (int32 tile_rows : {1, 7, 97, 500}) {
      ImageView<float> out(211, 97);
      rasterize(r, out, {threads, Vector2i(0, tile_rows), nullptr});
      expect_equal_everywhere(out, whole);
    }
  ImageView<float> assigned = r;
  expect_equal_everywhere(assigned, whole);
}

TEST(ImageViewRef, PrerasterizeIsABufferInTheSameCoordinates) {
  ImageView<float> a = ramp(50, 40);
  ImageViewRef<float> r = per_pixel_filter(a, [](float x) { return -x; });
  BBox2i const box(11, 13, 17, 5);
  BufferView<float> b = r.prerasterize(box);
  EXPECT_EQ(b.bbox(), box);
  EXPECT_EQ(b.cols(), 50);
  for (int32 y = 13; y < 18; ++y) {
    auto row = b.row(y);
    for (int32 x = 11; x < 28; ++x) ASSERT_EQ(row[x], -a(x, y));
  }
}

TEST(ImageViewRef, PrerasterizeOfMemoryIsInPlace) {
  ImageView<float> a = ramp(50, 40);
  ImageViewRef<float> r = a;
  BufferView<float> b = r.prerasterize(BBox2i(3, 4, 10, 10));
  EXPECT_EQ(b.buffer().data(), a.data()) << "no copy of an ImageView of the same pixel type";
  EXPECT_EQ(b(7, 8), a(7, 8));
  ImageViewRef<double> rd = a;  // converting: computed into a buffer
  BufferView<double> bd = rd.prerasterize(BBox2i(3, 4, 10, 10));
  EXPECT_EQ(bd.bbox(), BBox2i(3, 4, 10, 10));
  EXPECT_EQ(bd(7, 8), double(a(7, 8)));
}

TEST(ImageViewRef, RasterizeForwardsToTheChildForMemoryDestinations) {
  std::atomic<int> calls{0};
  ImageView<float> a = ramp(64, 32);
  auto counting = [c = &calls](float x) {
    c->fetch_add(1, std::memory_order_relaxed);
    return x + 1;
  };
  ImageViewRef<float> r = per_pixel_filter(a, counting);
  BBox2i const box(3, 4, 20, 10);
  ImageView<float> dest(20, 10);
  r.rasterize(dest, box);
  EXPECT_EQ(calls.load(), 200) << "each pixel computed once, straight into dest";
  StridedView<float> sv = dest;
  r.rasterize(sv, BBox2i(0, 0, 20, 10));
  EXPECT_EQ(sv(19, 9), a(19, 9) + 1);
  ImageView<double> other(20, 10);  // generic path
  r.rasterize(other, box);
  for (int32 y = 0; y < 10; ++y)
    for (int32 x = 0; x < 20; ++x) ASSERT_EQ(other(x, y), a(3 + x, 4 + y) + 1);
  EXPECT_THROW(r.rasterize(dest, BBox2i(0, 0, 5, 5)), ArgumentErr);
}

TEST(ImageViewRef, ComposesWithPerPixelViews) {
  ImageView<float> a = ramp(31, 17);
  ImageViewRef<float> r = a;
  auto sum = binary_per_pixel_filter(r, a, [](float x, float y) { return x + y; });
  ImageView<float> out = sum;
  for (int32 y = 0; y < 17; ++y)
    for (int32 x = 0; x < 31; ++x) ASSERT_EQ(out(x, y), 2 * a(x, y));
}

TEST(ImageViewRefConcurrency, ManyThreadsRasterizeOneRef) {
  ImageView<float> a = ramp(512, 300);
  ImageViewRef<float> r = per_pixel_filter(a, [](float x) { return x * 3; });
  ImageView<float> ref(512, 300);
  rasterize(r, ref, {1, Vector2i(0, 0), nullptr});
  for (int round = 0; round < 3; ++round) {
    ImageView<float> out(512, 300);
    rasterize(r, out, {4, Vector2i(0, 3), nullptr});
    ASSERT_TRUE(std::equal(out.begin(), out.end(), ref.begin()));
  }
}
} // namespace

TEST(ImageViewRef, RealCoordinatesReachAnInterpolatingView) {
  ImageView<float> s(4, 3);
  for (int32 y = 0; y < 3; ++y)
    for (int32 x = 0; x < 4; ++x) s(x, y) = float(10 * x + y);
  ImageViewRef<float> r = interpolate(s);
  EXPECT_FLOAT_EQ(r(0.5, 0.0), 5.0f);  // sub-pixel, not truncated to r(0, 0)
  EXPECT_FLOAT_EQ(r(1.25, 1.5), 12.5f + 1.5f);
  EXPECT_FLOAT_EQ(r(2, 0.5), 20.5f);  // mixed argument types
  EXPECT_EQ(r(2, 1), 21.0f);
  // A ref of a ref keeps the access.
  ImageViewRef<double> rr = r;
  EXPECT_DOUBLE_EQ(rr(0.5, 0.0), 5.0);
  // A view without sub-pixel access refuses a non-integer position instead of truncating.
  ImageViewRef<float> plain = s;
  EXPECT_EQ(plain(2.0, 1.0), 21.0f);
  EXPECT_THROW(plain(0.5, 0.0), vw::ArgumentErr);
}

namespace {
/// A view asking for square tiles that records the regions the rasterizer asks of it.
struct SquareRecorder : ImageViewBase<SquareRecorder> {
  using pixel_type = float;
  using result_type = float;
  static constexpr TileHint tile_hint = TileHint::squares;
  ImageView<float> im;
  std::shared_ptr<std::vector<BBox2i>> asked = std::make_shared<std::vector<BBox2i>>();
  std::shared_ptr<std::mutex> lock = std::make_shared<std::mutex>();
  int32 cols() const { return im.cols(); }
  int32 rows() const { return im.rows(); }
  int32 planes() const { return im.planes(); }
  float operator()(int32 x, int32 y, int32 p = 0) const { return im(x, y, p); }
  ImageView<float> prerasterize(BBox2i const& b) const {
    std::lock_guard<std::mutex> const g(*lock);
    asked->push_back(b);
    return im;
  }
};

/// The tiles rasterize_to_sink hands out for view, in no particular order.
template <class V> std::vector<BBox2i> sink_tiles(V const& view, int threads) {
  std::mutex m;
  std::vector<BBox2i> tiles;
  rasterize_to_sink(view, [&](ImageView<view_pixel_t<V>> const&, BBox2i const& where) {
    std::lock_guard<std::mutex> const g(m);
    tiles.push_back(where);
  }, {threads});
  return tiles;
}
} // namespace

TEST(ImageViewRef, GivesTheRasterizerTheWrappedViewsTileHint) {
  ImageView<float> a = ramp(600, 520);
  // The hint of the ref's type is bands; the ref tells the held view's at run time.
  static_assert(tile_hint_v<ImageViewRef<float>> == TileHint::bands);
  auto const t = transform(a, TranslateTransform(1.5, -2.25));
  static_assert(tile_hint_v<decltype(t)> == TileHint::squares);
  ImageViewRef<float> const r = t;
  EXPECT_EQ(tile_hint_of(r), TileHint::squares);
  EXPECT_EQ(tile_hint_of(ImageViewRef<double>(r)), TileHint::squares);  // a ref of a ref
  EXPECT_EQ(tile_hint_of(ImageViewRef<float>(a * 2.0f)), TileHint::bands);
  // A filter of the ref takes its child's squares, as a filter of the transform does.
  EXPECT_EQ(tile_hint_of(gaussian_filter(r, 1.0)), TileHint::squares);
  EXPECT_EQ(tile_hint_of(gaussian_filter(ImageViewRef<float>(a), 1.0)), TileHint::bands);
  for (int threads : {1, 2}) {
    std::vector<BBox2i> const tiles = sink_tiles(r, threads);
    ASSERT_EQ(tiles.size(), 9u);  // 256 x 256 squares over 600 x 520: 3 x 3
    for (BBox2i const& b : tiles) {
      EXPECT_LE(b.width(), square_tile_side);
      EXPECT_LE(b.height(), square_tile_side);
      EXPECT_TRUE(b.width() == square_tile_side || b.max().x() == 600);
    }
    std::vector<BBox2i> const bands = sink_tiles(ImageViewRef<float>(a * 2.0f), threads);
    for (BBox2i const& b : bands) EXPECT_EQ(b.width(), 600);
  }
  // rasterize into memory asks the held view for its squares too, and gives its pixels.
  SquareRecorder rec;
  rec.im = ramp(600, 520);
  ImageView<float> out(600, 520);
  rasterize(ImageViewRef<float>(rec), out, {2});
  ASSERT_EQ(rec.asked->size(), 9u);
  for (BBox2i const& b : *rec.asked) EXPECT_LE(b.width(), square_tile_side);
  EXPECT_EQ(out(599, 519), rec.im(599, 519));
  ImageView<float> const direct = t;
  ImageView<float> via_ref = r;
  EXPECT_EQ(via_ref(300, 300), direct(300, 300));
  EXPECT_EQ(via_ref(12, 500), direct(12, 500));
}
