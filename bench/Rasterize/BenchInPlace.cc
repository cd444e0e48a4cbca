// In-place per-pixel updates: `background += 0.1f * (source - background)` over a 4096 x 4096
// float image, against the hand-fused loop over the raw arrays (run in the same bands of
// rows on the same thread pool). The rasterizer must see that the expression reads the
// background only pixel for pixel, so it writes in place with no temporary (Aliasing.h), and
// its rows carry no __restrict (one buffer is read and written), yet the loop must vectorize
// as well as the fused one: want ours / fused <= 1.05.
//   vw_add/N      background += 0.1f * (source - background), N threads
//   vw_assign/N   background = background + 0.1f * (source - background)
//   fused/N       the raw loop, __restrict pointers, in 16-row bands
//   via_copy/N    the same update forced through a temporary (what a non-pointwise read costs)
// Run with --benchmark_repetitions=5; the table at the end gives median and min ratios.
#include <vw/Core/Settings.h>
#include <vw/Core/ThreadPool.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ManipulationViews.h>
#include <vw/Image/Rasterize.h>

#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdio>
#include <string>

namespace {
using namespace vw;

constexpr int32 kSize = 4096;
constexpr int32 kBandRows = 65536 / kSize;  // the rasterizer's default tile height

struct Images {
  ImageView<float> background{kSize, kSize}, source{kSize, kSize};
  Images() {
    for (int32 y = 0; y < kSize; ++y)
      for (int32 x = 0; x < kSize; ++x) {
        background(x, y) = float((x * 7 + y * 3) % 1000) * 1e-3f;
        source(x, y) = float((x + y * 11) % 977) * 1e-3f;
      }
  }
};
Images& images() {
  static Images im;
  return im;
}

void fused_update(float* __restrict bg, float const* __restrict src, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) bg[i] += 0.1f * (src[i] - bg[i]);
}

void finish(benchmark::State& s) {
  benchmark::DoNotOptimize(images().background.data());
  benchmark::ClobberMemory();
  s.SetBytesProcessed(int64_t(s.iterations()) * int64_t(kSize) * kSize * 3 * int64_t(sizeof(float)));
}

void vw_add(benchmark::State& s, int threads) {
  auto& im = images();
  vw_settings().set_default_num_threads(threads);
  for (auto _ : s) im.background += 0.1f * (im.source - im.background);
  finish(s);
}
void vw_assign(benchmark::State& s, int threads) {
  auto& im = images();
  vw_settings().set_default_num_threads(threads);
  for (auto _ : s) rasterize(im.background + 0.1f * (im.source - im.background), im.background, {threads, Vector2i(0, 0), nullptr});
  finish(s);
}
void fused(benchmark::State& s, int threads) {
  auto& im = images();
  std::size_t const bands = std::size_t(kSize / kBandRows), band = std::size_t(kBandRows) * kSize;
  for (auto _ : s)
    parallel_for(bands, [&](std::size_t t) { fused_update(im.background.data() + t * band, im.source.data() + t * band, band); },
                 threads);
  finish(s);
}
void via_copy(benchmark::State& s, int threads) {
  auto& im = images();
  RasterizeOptions const opt{threads, Vector2i(0, 0), nullptr};
  for (auto _ : s)
    detail::rasterize_checked(im.background + 0.1f * (im.source - im.background), FlipVerticalView<ImageView<float>>(im.background),
                              [&](auto const& src, auto const& dst, bool) { detail::rasterize_tiles(src, dst, opt); });
  finish(s);
}

} // namespace

int main(int argc, char** argv) {
  images();
  for (int t : {1, 2}) {
    bench::register_threaded("vw_add", t, vw_add);
    bench::register_threaded("vw_assign", t, vw_assign);
    bench::register_threaded("fused", t, fused);
    bench::register_threaded("via_copy", t, via_copy);
  }
  return bench::run_main(argc, argv, [] {}, [](bench::RatioReporter const& rep) {
    std::printf("\n%-34s %9s %9s %8s %9s  %s\n", "ratio = time(ours) / time(fused)", "ours_ms", "fused_ms",
                "median", "min", "want");
    for (int t : {1, 2})
      for (char const* ours : {"vw_add", "vw_assign", "via_copy"}) {
        std::string const num = bench::threads_name(ours, t);
        if (auto const r = rep.ratio(num, bench::threads_name("fused", t)); r.ok())
          std::printf("%-34s %9.2f %9.2f %8.3f %9.3f  %s\n", num.c_str(), r.num, r.den, r.median, r.fastest,
                      std::string(ours) == "via_copy" ? "(a copy's cost)" : "<= 1.05");
      }
  });
}
