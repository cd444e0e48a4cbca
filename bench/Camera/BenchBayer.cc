// Demosaicing of a 4096x4096 uint8 RGGB mosaic at 1 and 2 threads, into a reused destination:
//   vw   inverse_bayer_filter (gradient-corrected linear, 5x5 kernels), rasterized in tiles
//   cv   cv::cvtColor with COLOR_BayerBG2BGR (bilinear, 3x3) and COLOR_BayerBG2BGR_EA (edge
//        aware), OpenCV's name for the same pattern
// OpenCV's bilinear does less work per pixel (2-4 taps against our 5-13): the ratio says what
// the better quality costs. Ratios are time(vw) / time(OpenCV) of the medians
// (--benchmark_repetitions=5) and of the fastest repetitions.
//
// The mosaic is that of a colour image (smooth colour fields with sensor-like noise), so the
// runs can be checked: the three are different demosaicing algorithms, so "the same pixels"
// means the same colour image up to each algorithm's interpolation error. Each benchmark
// fails (SkipWithError) unless the PSNR of its result against the original colour image is
// at least kMinPsnr (30 dB), away from the 4-pixel border where the edge handling differs,
// and ours also scores that against each of OpenCV's. It is met with 8 dB or more to spare (the
// program prints the measured ones: about 39 to 44) and missed by far by a wrong pattern (15
// dB) or red and blue swapped (21 dB). (The noise here is independent per channel, which
// the gradient correction does not expect: on it ours scores about 1 dB below bilinear.
// Quality is measured on photographs, in the tests.)
#include <vw/Camera/BayerFilter.h>
#include <vw/Image/Algorithms.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Rasterize.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {
using namespace vw;

constexpr int32 kSize = 4096;

constexpr double kMinPsnr = 30;
constexpr int32 kBorder = 4;

struct Inputs {
  ImageView<PixelRGB<uint8_t>> truth;
  ImageView<uint8_t> raw;
  ImageView<PixelRGB<uint8_t>> out;
  cv::Mat mraw, mout;
  Inputs() : truth(kSize, kSize), raw(kSize, kSize), out(kSize, kSize) {
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> u(-4, 4);
    for (int32 y = 0; y < kSize; ++y)
      for (int32 x = 0; x < kSize; ++x) {
        double const s = std::sin(x * 0.013) * std::cos(y * 0.021), t = std::cos(x * 0.007 + y * 0.011);
        int const v[3] = {int(120 + 70 * s + 30 * t), int(110 + 60 * s - 20 * t), int(100 + 40 * s + 50 * t)};
        for (int c = 0; c < 3; ++c) truth(x, y)[c] = uint8_t(std::clamp(v[c] + u(rng), 0, 255));
        raw(x, y) = truth(x, y)[camera::bayer_color(camera::BayerPattern::RGGB, x, y)];
      }
    mraw = cv::Mat(kSize, kSize, CV_8UC1);
    std::memcpy(mraw.ptr<uint8_t>(), raw.data(), std::size_t(kSize) * kSize);
    mout = cv::Mat(kSize, kSize, CV_8UC3);
  }
};

/// PSNR in dB (8-bit peak) between two RGB images given as interleaved rows (`bgr`: the
/// second is in OpenCV's channel order), away from the border.
double psnr(uint8_t const* a, uint8_t const* b, bool b_is_bgr) {
  double se = 0;
  for (int32 y = kBorder; y < kSize - kBorder; ++y)
    for (int32 x = kBorder; x < kSize - kBorder; ++x)
      for (int c = 0; c < 3; ++c) {
        std::size_t const i = (std::size_t(y) * kSize + x) * 3;
        double const d = double(a[i + c]) - double(b[i + (b_is_bgr ? 2 - c : c)]);
        se += d * d;
      }
  double const n = 3.0 * (kSize - 2 * kBorder) * (kSize - 2 * kBorder);
  return se == 0 ? 99.0 : 10 * std::log10(255.0 * 255.0 * n / se);
}
uint8_t const* bytes(ImageView<PixelRGB<uint8_t>> const& im) { return reinterpret_cast<uint8_t const*>(im.data()); }

/// The measured figures, printed after the runs.
std::map<std::string, double>& figures() {
  static std::map<std::string, double> f;
  return f;
}

/// Fails the benchmark unless psnr >= kMinPsnr.
bool check(benchmark::State& state, char const* what, double psnr) {
  figures()[what] = psnr;
  if (psnr >= kMinPsnr) return true;
  state.SkipWithError((std::string(what) + ": PSNR " + std::to_string(psnr) + " dB < " +
                       std::to_string(kMinPsnr)).c_str());
  return false;
}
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
  if (!check(state, "vw_malvar vs original", psnr(bytes(in.truth), bytes(in.out), false))) return;
  // Against each of OpenCV's (computed here, outside the timing).
  ImageView<PixelRGB<uint8_t>> ours = copy(in.out);
  for (auto [code, what] : {std::pair{cv::COLOR_BayerBG2BGR, "vw_malvar vs cv_bilinear"},
                            std::pair{cv::COLOR_BayerBG2BGR_EA, "vw_malvar vs cv_ea"}}) {
    cv::Mat bgr;
    cv::cvtColor(in.mraw, bgr, code);
    if (!check(state, what, psnr(bytes(ours), bgr.ptr<uint8_t>(), true))) return;
  }
}

void cv_demosaic(benchmark::State& state, int threads, int code) {
  Inputs& in = inputs();
  cv::setNumThreads(threads);
  for (auto _ : state) {
    cv::cvtColor(in.mraw, in.mout, code);
    benchmark::ClobberMemory();
  }
  check(state, code == cv::COLOR_BayerBG2BGR ? "cv_bilinear vs original" : "cv_ea vs original",
        psnr(bytes(in.truth), in.mout.ptr<uint8_t>(), true));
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
    for (int threads : {1, 2}) vw::bench::register_threaded(e.name, threads, e.fn);
  return vw::bench::run_main(argc, argv, [] { inputs(); }, [](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-36s %9s %9s %8s %8s\n", "ratio = time(vw) / time(OpenCV)", "vw_ms", "cv_ms", "median", "fastest");
    for (int t : {1, 2})
      for (char const* peer : {"cv_bilinear", "cv_ea"}) {
        char what[64], x[64], y[64];
        std::snprintf(what, sizeof what, "malvar vs %s/%dt", peer, t);
        std::snprintf(x, sizeof x, "bayer/vw_malvar/%dt", t);
        std::snprintf(y, sizeof y, "bayer/%s/%dt", peer, t);
        if (auto const r = rep.ratio(x, y); r.ok())
          std::printf("%-36s %9.2f %9.2f %8.3f %8.3f\n", what, r.num, r.den, r.median, r.fastest);
      }
    std::printf("\nPSNR (dB, %d-pixel border excluded; each must be >= %.0f):\n", kBorder, kMinPsnr);
    for (auto const& [what, p] : figures()) std::printf("  %-28s %6.2f\n", what.c_str(), p);
  });
}
