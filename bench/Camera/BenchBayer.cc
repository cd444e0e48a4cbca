// Demosaicing of a 4096x4096 uint8 RGGB mosaic at 1 and 2 threads, into a reused destination:
//   vw   inverse_bayer_filter (gradient-corrected linear, 5x5 kernels), rasterized in tiles
//   cv   cv::cvtColor with COLOR_BayerBG2BGR (bilinear, 3x3) and COLOR_BayerBG2BGR_EA (edge
//        aware), OpenCV's name for the same pattern
// OpenCV's bilinear does less work per pixel (2-4 taps against our 5-13): the ratio says what
// the better quality costs. Ratios are time(vw) / time(OpenCV) of the medians
// (--benchmark_repetitions=5) and of the fastest repetitions.
#include <vw/Camera/BayerFilter.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Rasterize.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace {
using namespace vw;

constexpr int32 kSize = 4096;

struct Inputs {
  ImageView<uint8_t> raw;
  ImageView<PixelRGB<uint8_t>> out;
  cv::Mat mraw, mout;
  Inputs() : raw(kSize, kSize), out(kSize, kSize) {
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> u(0, 40);
    for (int32 y = 0; y < kSize; ++y)
      for (int32 x = 0; x < kSize; ++x)
        raw(x, y) = uint8_t(100 + 80 * std::sin(x * 0.013) * std::cos(y * 0.021) + u(rng));
    mraw = cv::Mat(kSize, kSize, CV_8UC1);
    std::memcpy(mraw.ptr<uint8_t>(), raw.data(), std::size_t(kSize) * kSize);
    mout = cv::Mat(kSize, kSize, CV_8UC3);
  }
};
Inputs& inputs() {
  static Inputs in;
  return in;
}

void vw_malvar(benchmark::State& state, int threads) {
  Inputs& in = inputs();
  RasterizeOptions opt;
  opt.num_threads = threads;
  auto view = camera::inverse_bayer_filter(in.raw, camera::BayerPattern::RGGB);
  for (auto _ : state) {
    rasterize(view, in.out, opt);
    benchmark::ClobberMemory();
  }
}

void cv_demosaic(benchmark::State& state, int threads, int code) {
  Inputs& in = inputs();
  cv::setNumThreads(threads);
  for (auto _ : state) {
    cv::cvtColor(in.mraw, in.mout, code);
    benchmark::ClobberMemory();
  }
}

using BenchFn = void (*)(benchmark::State&, int);

} // namespace

int main(int argc, char** argv) {
  struct Entry { char const* name; BenchFn fn; };
  std::vector<Entry> const entries = {
      {"bayer/vw_malvar", vw_malvar},
      {"bayer/cv_bilinear", [](benchmark::State& s, int t) { cv_demosaic(s, t, cv::COLOR_BayerBG2BGR); }},
      {"bayer/cv_ea", [](benchmark::State& s, int t) { cv_demosaic(s, t, cv::COLOR_BayerBG2BGR_EA); }},
  };
  for (auto const& e : entries)
    for (int threads : {1, 2}) {
      vw::bench::register_threaded(e.name, threads, e.fn);
    }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  inputs();
  vw::bench::RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  benchmark::Shutdown();
  std::printf("\n%-36s %9s %9s %8s %8s\n", "ratio = time(vw) / time(OpenCV)", "vw_ms", "cv_ms", "median", "fastest");
  for (int t : {1, 2})
    for (char const* peer : {"cv_bilinear", "cv_ea"}) {
      char what[64], x[64], y[64];
      std::snprintf(what, sizeof what, "malvar vs %s/%dt", peer, t);
      std::snprintf(x, sizeof x, "bayer/vw_malvar/%dt", t);
      std::snprintf(y, sizeof y, "bayer/%s/%dt", peer, t);
      double const tx = rep.time(x), ty = rep.time(y), mx = rep.min_time(x), my = rep.min_time(y);
      if (tx == 0 || ty == 0) continue;
      std::printf("%-36s %9.2f %9.2f %8.3f %8.3f\n", what, tx, ty, tx / ty, mx / my);
    }
  return 0;
}
