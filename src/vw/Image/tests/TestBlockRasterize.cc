// Tests of <vw/Image/BlockRasterize.h>.
#include <vw/Image/BlockRasterize.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewRef.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/Rasterize.h>

#include <vw/Core/Cache.h>
#include <vw/Core/Progress.h>
#include <vw/Core/Thread.h>

#include <gtest/gtest.h>

#include "ViewTestSupport.h"

#include <algorithm>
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


/// A per-pixel functor that counts its calls.
struct Counting {
  std::atomic<long>* calls;
  float operator()(float x) const {
    calls->fetch_add(1, std::memory_order_relaxed);
    return std::sqrt(x) * 2 + 1;
  }
};



TEST(BlockCache, EqualsTheChildEverywhere) {
  ImageView<float> a = ramp(77, 45, 2);
  std::atomic<long> calls{0};
  auto v = per_pixel_filter(a, Counting{&calls});
  Cache cache(1 << 24);
  for (Vector2i bs : block_sizes()) {
    auto c = block_cache(v, bs, cache);
    EXPECT_EQ(c.cols(), 77);
    EXPECT_EQ(c.planes(), 2);
    EXPECT_TRUE(same(c, v)) << bs.x();
    for (int32 p = 0; p < 2; ++p)
      for (int32 y = 0; y < 45; ++y) {
        auto r = c.row(y, p);
        for (int32 x = 0; x < 77; ++x) ASSERT_EQ(r[x], v(x, y, p));
        for (int32 x = 76; x >= 0; x -= 5) ASSERT_EQ(r[x], v(x, y, p));
      }
    ImageView<float> out = c;  // tiles of the cache's hint
    EXPECT_TRUE(same(out, v));
    ImageView<float> out2(77, 45, 2);
    rasterize(c, out2, {1, Vector2i(10, 9), nullptr});
    EXPECT_TRUE(same(out2, v));
  }
}

TEST(BlockCache, PrerasterizeInsideOneBlockSharesTheCachedPixels) {
  ImageView<float> a = ramp(100, 100);
  Cache cache(1 << 24);
  auto c = block_cache(a, Vector2i(32, 32), cache);
  BufferView<float> inside = c.prerasterize(BBox2i(33, 40, 10, 10));
  EXPECT_EQ(inside.bbox(), BBox2i(32, 32, 32, 32));
  EXPECT_EQ(inside.buffer().data(), c.block(1, 1)->data());
  EXPECT_EQ(inside(40, 45), a(40, 45));
  ImageViewRef<float> r = c;  // the ref passes the in-place block through
  EXPECT_EQ(r.prerasterize(BBox2i(33, 40, 10, 10)).buffer().data(), c.block(1, 1)->data());
  BufferView<float> across = c.prerasterize(BBox2i(20, 20, 30, 50));
  EXPECT_EQ(across.bbox(), BBox2i(20, 20, 30, 50));
  for (int32 y = 20; y < 70; ++y)
    for (int32 x = 20; x < 50; ++x) ASSERT_EQ(across(x, y), a(x, y));
}

TEST(BlockCache, ReadingTwiceComputesEachPixelOnce) {
  ImageView<float> a = ramp(200, 150);
  std::atomic<long> calls{0};
  Cache cache(1 << 24);
  auto c = block_cache(per_pixel_filter(a, Counting{&calls}), Vector2i(64, 64), cache);
  EXPECT_EQ(calls.load(), 0) << "nothing computed before a read";
  ImageView<float> first(200, 150), second(200, 150);
  rasterize(c, first, {1, Vector2i(50, 50), nullptr});
  EXPECT_EQ(calls.load(), 200L * 150);
  rasterize(c, second, {2, Vector2i(30, 70), nullptr});
  ImageView<float> third = c;
  EXPECT_EQ(calls.load(), 200L * 150) << "second and third reads come from the cache";
  EXPECT_TRUE(same(first, second));
  EXPECT_TRUE(same(first, third));
  EXPECT_GT(cache.hits(), 0u);
  // Reading a region computes only the blocks it meets.
  calls = 0;
  c.invalidate();
  ImageView<float> part(10, 10);
  c.rasterize(part, BBox2i(60, 60, 10, 10));  // blocks (0,0),(1,0),(0,1),(1,1)
  EXPECT_EQ(calls.load(), 4L * 64 * 64);
  EXPECT_EQ(part(0, 0), c(60, 60));
  EXPECT_EQ(calls.load(), 4L * 64 * 64);
}

TEST(BlockCache, TinyCacheRegeneratesAndStaysCorrect) {
  ImageView<float> a = ramp(120, 90);
  std::atomic<long> calls{0};
  auto v = per_pixel_filter(a, Counting{&calls});
  ImageView<float> ref = v;
  calls = 0;
  Cache cache(16 * 16 * sizeof(float));  // room for one block
  auto c = block_cache(v, Vector2i(16, 16), cache);
  ImageView<float> first(120, 90), second(120, 90);
  rasterize(c, first, {1, Vector2i(16, 16), nullptr});
  rasterize(c, second, {1, Vector2i(16, 16), nullptr});
  EXPECT_TRUE(same(first, ref));
  EXPECT_TRUE(same(second, ref));
  EXPECT_GT(calls.load(), 120L * 90) << "evicted blocks were regenerated";
  EXPECT_LE(cache.size(), cache.max_size());
  EXPECT_GT(cache.evictions(), 0u);
}

TEST(BlockCache, UsesTheSystemCacheByDefault) {
  ImageView<float> a = ramp(40, 40);
  vw_system_cache().reset_counters();
  auto c = block_cache(a, Vector2i(16, 16));
  EXPECT_EQ(c(20, 20), a(20, 20));
  EXPECT_EQ(c(21, 20), a(21, 20));
  EXPECT_GE(vw_system_cache().hits() + vw_system_cache().misses(), 2u);
}

TEST(BlockCacheConcurrency, ManyThreadsReadOneCachedView) {
  ImageView<float> a = ramp(333, 222);
  std::atomic<long> calls{0};
  auto v = per_pixel_filter(a, Counting{&calls});
  ImageView<float> ref(333, 222);
  rasterize(v, ref, {1, Vector2i(v.cols(), v.rows())});  // one tile, serially
  calls = 0;
  for (std::size_t cache_bytes : {std::size_t(1) << 24, std::size_t(3 * 32 * 32 * sizeof(float))}) {
    Cache cache(cache_bytes);
    auto c = block_cache(v, Vector2i(32, 32), cache);
    for (int threads : {2, 4})
      for (Vector2i bs : {Vector2i(17, 23), Vector2i(64, 64), Vector2i(400, 1)}) {
        ImageView<float> out(333, 222);
        rasterize(c, out, {threads, bs, nullptr});
        EXPECT_TRUE(std::equal(out.begin(), out.end(), ref.begin()));
        ImageView<float> out2(333, 222);
        rasterize(c, out2, {threads, Vector2i(0, 5), nullptr});
        EXPECT_TRUE(std::equal(out2.begin(), out2.end(), ref.begin()));
      }
    if (cache_bytes > (1u << 20)) {
      EXPECT_EQ(calls.load(), 333L * 222) << "each pixel computed once";
    }
    calls = 0;
  }
}
} // namespace
