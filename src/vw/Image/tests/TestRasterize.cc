// Tests of <vw/Image/Rasterize.h>: the tile grid, the rasterizer (destination and sink forms),
// tile hints (TileHint.h) and scratch tile buffers.
#include <vw/Image/BlockRasterize.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewRef.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/TileHint.h>

#include <vw/Core/Cache.h>
#include <vw/Core/Progress.h>
#include <vw/Core/ScratchArena.h>
#include <vw/Core/Thread.h>

#include <gtest/gtest.h>

#include "ViewTestSupport.h"

#include <algorithm>
#include <functional>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <numeric>
#include <set>
#include <vector>

namespace {
using namespace vw;
using test::ramp;
using test::same;
using test::block_sizes;




TEST(BlockGrid, CoversTheImageRowMajor) {
  BlockGrid g(10, 7, Vector2i(4, 3));
  EXPECT_EQ(g.blocks_x(), 3);
  EXPECT_EQ(g.blocks_y(), 3);
  EXPECT_EQ(g.size(), 9u);
  EXPECT_EQ(g.bbox(0), BBox2i(0, 0, 4, 3));
  EXPECT_EQ(g.bbox(2), BBox2i(8, 0, 2, 3));
  EXPECT_EQ(g.bbox(8), BBox2i(8, 6, 2, 1));
  EXPECT_EQ(BlockGrid(0, 5, Vector2i(4, 4)).size(), 0u);
  EXPECT_THROW(BlockGrid(4, 4, Vector2i(0, 4)), ArgumentErr);
}

TEST(Rasterize, SerialIdenticalForAnyBlockSize) {
  ImageView<float> a = ramp(53, 37, 2);
  auto v = per_pixel_filter(a, [](float x) { return std::sin(x) + x; });
  ImageView<float> ref(53, 37, 2);
  rasterize(v, ref, {1, Vector2i(v.cols(), v.rows())});  // one tile, serially
  for (Vector2i bs : block_sizes()) {
    ImageView<float> out(53, 37, 2);
    rasterize(v, out, {1, bs, nullptr});
    EXPECT_TRUE(same(out, ref)) << bs.x() << "x" << bs.y();
    // A non-memory destination (a BufferView over a fresh image) goes the generic way.
    ImageView<float> mem(53, 37, 2);
    BufferView<float> dst(mem, BBox2i(0, 0, 53, 37));
    rasterize(v, dst, {1, bs, nullptr});
    EXPECT_TRUE(same(mem, ref)) << bs.x() << "x" << bs.y();
  }
  ImageView<float> wrong(5, 5);
  EXPECT_THROW(rasterize(v, wrong), ArgumentErr);
}

TEST(RasterizeConcurrency, IdenticalForAnyThreadCountAndBlockSize) {
  ImageView<float> a = ramp(301, 167);
  ImageViewRef<float> v = per_pixel_filter(a, [](float x) { return std::sin(x) * x; });
  ImageView<float> ref(301, 167);
  rasterize(v, ref, {1, Vector2i(v.cols(), v.rows())});  // one tile, serially
  for (int threads : {1, 2, 3, 8})
    for (Vector2i bs : block_sizes()) {
      if (bs.x() * bs.y() < 16 && threads > 2) continue;  // 1x1 blocks: keep the test quick
      ImageView<float> out(301, 167);
      rasterize(v, out, {threads, bs, nullptr});
      EXPECT_TRUE(std::equal(out.begin(), out.end(), ref.begin())) << threads << " " << bs.x();
    }
}

TEST(RasterizeConcurrency, ProgressReachesOneAndAbortThrows) {
  ImageView<float> a = ramp(256, 256);
  ImageView<float> out(256, 256);
  ProgressCallback progress;
  rasterize(a, out, {2, Vector2i(32, 32), &progress});
  EXPECT_DOUBLE_EQ(progress.progress(), 1.0);
  EXPECT_TRUE(std::equal(out.begin(), out.end(), a.begin()));

  // Abort from inside the computation after a few blocks.
  std::atomic<long> calls{0};
  ProgressCallback abort_me;
  auto v = per_pixel_filter(a, [&](float x) {
    if (calls.fetch_add(1, std::memory_order_relaxed) == 5 * 32 * 32) abort_me.request_abort();
    return x;
  });
  ImageView<float> out2(256, 256);
  EXPECT_THROW(rasterize(v, out2, {2, Vector2i(32, 32), &abort_me}), Aborted);
  EXPECT_LT(calls.load(), 256L * 256) << "stopped early";
  EXPECT_LT(abort_me.progress(), 1.0);
}

TEST(RasterizeToSinkConcurrency, SinkGetsEveryBlockOnceAndMemoryIsBounded) {
  ImageView<float> a = ramp(250, 130, 2);
  auto v = per_pixel_filter(a, [](float x) { return x * 2; });
  for (int threads : {1, 2, 4}) {
    Mutex mutex;
    std::vector<int> seen(BlockGrid(250, 130, Vector2i(32, 24)).size(), 0);
    std::set<float const*> buffers;
    std::vector<std::weak_ptr<void>> live;
    std::size_t peak_live = 0;
    ImageView<float> assembled(250, 130, 2);
    std::atomic<int> inside{0}, peak_inside{0};
    ProgressCallback progress;
    rasterize_to_sink(
        v,
        [&](ImageView<float> const& block, BBox2i const& where) {
          int const now = inside.fetch_add(1) + 1;
          int prev = peak_inside.load();
          while (now > prev && !peak_inside.compare_exchange_weak(prev, now)) {}
          BlockGrid g(250, 130, Vector2i(32, 24));
          {
            std::lock_guard<Mutex> lock(mutex);
            seen[g.index(g.block_col(where.min().x()), g.block_row(where.min().y()))]++;
            buffers.insert(block.data());
            std::erase_if(live, [](auto const& w) { return w.expired(); });
            std::shared_ptr<void> const& mine = block.buffer();
            bool const known = std::any_of(live.begin(), live.end(), [&](auto const& w) {
              return !w.owner_before(mine) && !mine.owner_before(w);
            });
            if (!known) live.push_back(mine);
            peak_live = std::max(peak_live, live.size());
          }
          EXPECT_EQ(block.cols(), where.width());
          EXPECT_EQ(block.rows(), where.height());
          EXPECT_EQ(block.planes(), 2);
          for (int32 p = 0; p < 2; ++p)
            for (int32 y = 0; y < block.rows(); ++y)
              for (int32 x = 0; x < block.cols(); ++x)
                assembled(where.min().x() + x, where.min().y() + y, p) = block(x, y, p);
          inside.fetch_sub(1);
        },
        {threads, Vector2i(32, 24), &progress});
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));
    EXPECT_TRUE(same(assembled, v));
    EXPECT_LE(peak_inside.load(), threads);
    EXPECT_LE(peak_live, std::size_t(threads));
    EXPECT_LT(buffers.size(), seen.size() / 2) << "block memory is reused per thread";
    EXPECT_DOUBLE_EQ(progress.progress(), 1.0);
  }
}

TEST(RasterizeToSinkConcurrency, AbortStopsEarly) {
  ImageView<float> a = ramp(512, 512);
  ProgressCallback progress;
  std::atomic<int> blocks{0};
  EXPECT_THROW(rasterize_to_sink(a,
                                 [&](ImageView<float> const&, BBox2i const&) {
                                   if (blocks.fetch_add(1) == 3) progress.request_abort();
                                 },
                                 {2, Vector2i(16, 16), &progress}),
               Aborted);
  EXPECT_LT(blocks.load(), 32 * 32);
}


/// A view of x + 1000 y that asks for tiles of shape H and records the tiles it is asked for.
template <TileHint H> struct Probe : ImageViewBase<Probe<H>> {
  using pixel_type = float;
  using result_type = float;
  using prerasterize_type = Probe;
  static constexpr TileHint tile_hint = H;
  int32 c = 0, r = 0;
  std::shared_ptr<std::vector<BBox2i>> asked = std::make_shared<std::vector<BBox2i>>();
  std::shared_ptr<std::mutex> mutex = std::make_shared<std::mutex>();
  int32 cols() const { return c; }
  int32 rows() const { return r; }
  int32 planes() const { return 1; }
  float operator()(int32 x, int32 y, int32 = 0) const { return float(x + 1000 * y); }
  Probe const& prerasterize(BBox2i const& b) const {
    std::lock_guard lock(*mutex);
    asked->push_back(b);
    return *this;
  }
  template <class D> void rasterize(D const& d, BBox2i const& b) const { vw::rasterize(prerasterize(b), d, b); }
  MemoryReads reads_memory(MemoryLayout const&) const { return MemoryReads::none; }
};

/// The tiles the rasterizer asks a view for, sorted.
template <TileHint H> std::vector<BBox2i> tiles_asked(int32 cols, int32 rows, Vector2i tile_size, int threads) {
  Probe<H> v;
  v.c = cols;
  v.r = rows;
  ImageView<float> out(cols, rows);
  rasterize(v, out, {threads, tile_size, nullptr});
  for (int32 y = 0; y < rows; ++y)
    for (int32 x = 0; x < cols; ++x) EXPECT_EQ(out(x, y), float(x + 1000 * y));
  std::vector<BBox2i> t = *v.asked;
  std::sort(t.begin(), t.end(), [](BBox2i const& a, BBox2i const& b) {
    return std::pair(a.min().y(), a.min().x()) < std::pair(b.min().y(), b.min().x());
  });
  return t;
}

TEST(TileHint, ComposedViewsTakeTheStrictestHint) {
  static_assert(tile_hint_v<ImageView<float>> == TileHint::bands);
  static_assert(tile_hint_v<Probe<TileHint::bands>> == TileHint::bands);
  static_assert(tile_hint_v<Probe<TileHint::squares>> == TileHint::squares);
  using Sq = Probe<TileHint::squares>;
  using Band = Probe<TileHint::bands>;
  auto f = [](float x) { return x; };
  static_assert(tile_hint_v<decltype(per_pixel_filter(std::declval<Sq>(), f))> == TileHint::squares);
  static_assert(tile_hint_v<decltype(per_pixel_filter(std::declval<Band>(), f))> == TileHint::bands);
  static_assert(tile_hint_v<decltype(binary_per_pixel_filter(std::declval<Band>(), std::declval<Sq>(),
                                                             std::plus<>()))> == TileHint::squares);
  static_assert(tile_hint_v<BlockRasterizeView<Band>> == TileHint::squares);
  EXPECT_EQ(TileHint::bands | TileHint::squares, TileHint::squares);
  EXPECT_EQ(TileHint::bands | TileHint::bands, TileHint::bands);
}

TEST(TileHint, SizesOfTheHints) {
  EXPECT_EQ(tile_size_of(TileHint::bands, 1000, 600), Vector2i(1000, 65));
  EXPECT_EQ(tile_size_of(TileHint::bands, 100000, 600), Vector2i(100000, 1));
  EXPECT_EQ(tile_size_of(TileHint::bands, 10, 20), Vector2i(10, 20));
  EXPECT_EQ(tile_size_of(TileHint::squares, 1000, 600), Vector2i(256, 256));
  EXPECT_EQ(tile_size_of(TileHint::squares, 100, 600), Vector2i(100, 256));
}

TEST(Rasterize, TilesFollowTheViewsHint) {
  // Bands: full width, about 64K pixels each.
  std::vector<BBox2i> bands = tiles_asked<TileHint::bands>(1000, 600, Vector2i(0, 0), 1);
  ASSERT_EQ(bands.size(), 10u);  // ceil(600 / 65)
  for (std::size_t i = 0; i < bands.size(); ++i)
    EXPECT_EQ(bands[i], BBox2i(0, int32(i) * 65, 1000, std::min<int32>(65, 600 - int32(i) * 65)));
  // Squares: 256 x 256, smaller at the right and bottom edges.
  std::vector<BBox2i> squares = tiles_asked<TileHint::squares>(1000, 600, Vector2i(0, 0), 2);
  ASSERT_EQ(squares.size(), 12u);
  BlockGrid const g(1000, 600, Vector2i(256, 256));
  for (std::size_t k = 0; k < g.size(); ++k) EXPECT_EQ(squares[k], g.bbox(k));
  // options.tile_size overrides, per component.
  for (BBox2i const& b : tiles_asked<TileHint::bands>(1000, 600, Vector2i(0, 7), 2))
    EXPECT_TRUE(b.width() == 1000 && b.height() <= 7 && (b.height() == 7 || b.max().y() == 600)) << b;
  for (BBox2i const& b : tiles_asked<TileHint::squares>(1000, 600, Vector2i(0, 7), 1))
    EXPECT_TRUE(b.width() <= 256 && b.height() <= 7) << b;
  std::vector<BBox2i> blocks = tiles_asked<TileHint::squares>(1000, 600, Vector2i(100, 50), 2);
  EXPECT_EQ(blocks.size(), 120u);
  for (BBox2i const& b : blocks) EXPECT_TRUE(b.width() == 100 && b.height() == 50) << b;
}

TEST(Rasterize, ComposedViewsAreCutInTheirChildrensTiles) {
  Probe<TileHint::squares> v;
  v.c = 600;
  v.r = 520;
  auto composed = per_pixel_filter(v, [](float x) { return x + 1; });
  ImageView<float> out = composed;  // assignment: the rasterizer with its default options
  EXPECT_EQ(out(599, 519), float(599 + 1000 * 519 + 1));
  EXPECT_EQ(v.asked->size(), 9u);  // 3 x 3 squares
  for (BBox2i const& b : *v.asked) EXPECT_TRUE(b.width() <= 256 && b.height() <= 256) << b;
}

TEST(RasterizeToSink, TilesFollowTheHintUnlessGiven) {
  Probe<TileHint::squares> v;
  v.c = 300;
  v.r = 300;
  std::mutex m;
  std::vector<BBox2i> got;
  auto sink = [&](ImageView<float> const& tile, BBox2i const& where) {
    EXPECT_EQ(tile(0, 0), v(where.min().x(), where.min().y()));
    std::lock_guard lock(m);
    got.push_back(where);
  };
  rasterize_to_sink(v, sink, {2, Vector2i(0, 0), nullptr});
  EXPECT_EQ(got.size(), 4u);  // 256 + 44 in each direction
  got.clear();
  rasterize_to_sink(v, sink, {2, Vector2i(300, 10), nullptr});
  EXPECT_EQ(got.size(), 30u);
}

TEST(Rasterize, ScratchTileBuffersAreReusedAndNestedOnesAreDistinct) {
  // A tile buffer held while a nested one is borrowed (a filter over a transform): distinct
  // memory, and both are reused tile after tile with no new allocation.
  std::size_t allocations = 0;
  for (int round = 0; round < 4; ++round) {
    ImageView<float> outer = detail::scratch_image<float>(256, 256, 1);
    ImageView<float> inner = detail::scratch_image<float>(260, 260, 1);
    EXPECT_NE(outer.data(), inner.data());
    std::fill(outer.begin(), outer.end(), 1.0f);
    std::fill(inner.begin(), inner.end(), 2.0f);
    EXPECT_EQ(outer(255, 255), 1.0f);
    if (round == 0) allocations = scratch_arena_stats().allocations;
    EXPECT_EQ(scratch_arena_stats().allocations, allocations) << round;
  }
}

} // namespace
