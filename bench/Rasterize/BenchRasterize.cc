// Rasterization speed on a compute-bound per-pixel view, sqrt(exp(a)) + sin(b) over two
// 4096 x 4096 float images:
//   direct/N      rasterize with N threads (the view's hint: row bands)
//   block/N       rasterize in 256 x 256 tiles (tile_size), N threads
//   block_bands/1 rasterize in 4096 x 16 tiles given as tile_size (the shape of the bands)
//   ref/1         the same view behind an ImageViewRef<float>, 1 thread (row bands, one
//                 virtual rasterize per band, straight into the destination)
//   ref_block/1   the ref in 256 x 256 tiles
//   cache_hit/1   a warm block_cache of the view, 1 thread, the cache's hint (squares: each
//                 tile is one cached block, read in place: one copy)
//   cache_hit_bands/1  the same in full-width bands (each band assembled from 16 cached
//                 blocks, then copied)
//   cache_hit_block/1  the same with the cache's block size given as tile_size
//   copy/1        rasterizing a plain ImageView, 1 thread (the memory-bound floor)
// After the runs it prints ratios of the median and of the fastest real times (run with
// --benchmark_repetitions=5; on a shared machine check the load first, and trust the
// min ratio more: interference only ever slows a run down).
#include <vw/Core/Cache.h>
#include <vw/Image/BlockRasterize.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewRef.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/Rasterize.h>

#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {
using namespace vw;

constexpr int32 kSize = 4096;

struct Expensive {
  float operator()(float a, float b) const { return std::sqrt(std::exp(a)) + std::sin(b); }
};

ImageView<float> const& input(int which) {
  static ImageView<float> const images[2] = {[] {
    ImageView<float> im(kSize, kSize);
    for (int32 y = 0; y < kSize; ++y)
      for (int32 x = 0; x < kSize; ++x) im(x, y) = float((x * 7 + y * 3) % 1000) * 1e-3f;
    return im;
  }(), [] {
    ImageView<float> im(kSize, kSize);
    for (int32 y = 0; y < kSize; ++y)
      for (int32 x = 0; x < kSize; ++x) im(x, y) = float((x + y * 11) % 977) * 1e-2f;
    return im;
  }()};
  return images[which];
}

auto expensive_view() { return binary_per_pixel_filter(input(0), input(1), Expensive()); }

ImageView<float>& output() {
  static ImageView<float> out(kSize, kSize);
  return out;
}

void finish(benchmark::State& state) {
  benchmark::DoNotOptimize(output().data());
  state.SetItemsProcessed(state.iterations() * int64_t(kSize) * kSize);
}

void direct(benchmark::State& state) {
  auto v = expensive_view();
  int const threads = int(state.range(0));
  for (auto _ : state) rasterize(v, output(), {threads, Vector2i(0, 0), nullptr});
  finish(state);
}

void block(benchmark::State& state) {
  auto v = expensive_view();
  int const threads = int(state.range(0));
  for (auto _ : state) rasterize(v, output(), {threads, Vector2i(256, 256), nullptr});
  finish(state);
}

void block_bands(benchmark::State& state) {
  auto v = expensive_view();
  int const threads = int(state.range(0));
  for (auto _ : state) rasterize(v, output(), {threads, Vector2i(kSize, 16), nullptr});
  finish(state);
}

void ref(benchmark::State& state) {
  ImageViewRef<float> v = expensive_view();
  int const threads = int(state.range(0));
  for (auto _ : state) rasterize(v, output(), {threads, Vector2i(0, 0), nullptr});
  finish(state);
}

void ref_block(benchmark::State& state) {
  ImageViewRef<float> v = expensive_view();
  int const threads = int(state.range(0));
  for (auto _ : state) rasterize(v, output(), {threads, Vector2i(256, 256), nullptr});
  finish(state);
}

void cache_hit_block(benchmark::State& state) {
  Cache cache(std::size_t(256) << 20);
  auto v = block_cache(expensive_view(), Vector2i(256, 256), cache);
  int const threads = int(state.range(0));
  rasterize(v, output(), {2, Vector2i(0, 0), nullptr});
  for (auto _ : state) rasterize(v, output(), {threads, Vector2i(256, 256), nullptr});
  finish(state);
}

void cache_hit(benchmark::State& state) {
  Cache cache(std::size_t(256) << 20);
  auto v = block_cache(expensive_view(), Vector2i(256, 256), cache);
  int const threads = int(state.range(0));
  rasterize(v, output(), {2, Vector2i(0, 0), nullptr});  // warm: every block computed
  for (auto _ : state) rasterize(v, output(), {threads, Vector2i(0, 0), nullptr});
  finish(state);
}

void cache_hit_bands(benchmark::State& state) {
  Cache cache(std::size_t(256) << 20);
  auto v = block_cache(expensive_view(), Vector2i(256, 256), cache);
  int const threads = int(state.range(0));
  rasterize(v, output(), {2, Vector2i(0, 0), nullptr});  // warm: every block computed
  for (auto _ : state) rasterize(v, output(), {threads, Vector2i(kSize, 16), nullptr});
  finish(state);
}

void copy(benchmark::State& state) {
  int const threads = int(state.range(0));
  for (auto _ : state) rasterize(input(0), output(), {threads, Vector2i(0, 0), nullptr});
  finish(state);
}


} // namespace

int main(int argc, char** argv) {
  input(0);
  input(1);
  // Times in ns (Google Benchmark's default unit); the argument is the thread count.
  auto reg = [](char const* name, void (*fn)(benchmark::State&), int threads) {
    vw::bench::register_timed(name, fn, benchmark::kNanosecond)->Arg(threads);
  };
  for (int t : {1, 2}) reg("direct", direct, t);
  for (int t : {1, 2}) reg("block", block, t);
  struct Single { char const* name; void (*fn)(benchmark::State&); };
  Single const singles[] = {{"block_bands", block_bands}, {"ref", ref}, {"ref_block", ref_block},
                            {"cache_hit", cache_hit},     {"cache_hit_bands", cache_hit_bands},
                            {"cache_hit_block", cache_hit_block}, {"copy", copy}};
  for (Single const& one : singles) reg(one.name, one.fn, 1);  // at one thread
  return vw::bench::run_main(argc, argv, [] {}, [](vw::bench::RatioReporter const& rep) {
    struct Ratio {
      char const* what;
      char const* num;
      char const* den;
      char const* want;
    };
    Ratio const ratios[] = {
        {"speed-up 1 -> 2 threads", "direct/1", "direct/2", ">= 1.7"},
        {"speed-up 1 -> 2 threads, blocks", "block/1", "block/2", ">= 1.7"},
        {"block 256x256 / row bands (1 thr)", "block/1", "direct/1", "~1"},
        {"block 256x256 / row bands (2 thr)", "block/2", "direct/2", "~1"},
        {"tiles 4096x16 / row bands", "block_bands/1", "direct/1", "~1"},
        {"ImageViewRef / direct (1 thr)", "ref/1", "direct/1", "~1"},
        {"ImageViewRef / direct, blocks", "ref_block/1", "block/1", "~1"},
        {"block_cache hit (hint) / plain copy", "cache_hit/1", "copy/1", "~1"},
        {"block_cache hit in bands / copy", "cache_hit_bands/1", "copy/1", "small"},
        {"block_cache hit aligned / copy", "cache_hit_block/1", "copy/1", "~1"},
        {"block_cache hit / compute", "cache_hit/1", "direct/1", "<< 1"},
    };
    std::printf("\n%-36s %10s %10s %8s %10s  %s\n", "ratio (real time)", "num_ms", "den_ms", "median",
                "min_ratio", "want");
    for (Ratio const& r : ratios) {
      if (auto const q = rep.ratio(r.num, r.den); q.ok())  // times in ns
        std::printf("%-36s %10.2f %10.2f %8.3f %10.3f  %s\n", r.what, q.num * 1e-6, q.den * 1e-6, q.median,
                    q.fastest, r.want);
    }
  });
}
