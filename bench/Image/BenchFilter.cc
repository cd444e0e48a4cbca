// The filters of <vw/Image/Filter.h> on 4096x4096 images next to OpenCV, at 1 and 2 threads:
//   gauss_gray  gaussian_filter(im, 3) on float32            vs cv::GaussianBlur, ksize 25
//   gauss_rgb   the same on PixelRGB<float32>                 vs cv::GaussianBlur on CV_32FC3
//   conv5       a 5x5 convolution_filter (random weights)     vs cv::filter2D (flipped kernel)
//   sep7        separable_convolution_filter, 7 + 7 random    vs cv::sepFilter2D (flipped)
// All with constant edge extension (BORDER_REPLICATE), into destinations allocated once. The
// table at the end gives time(vw) / time(OpenCV), median of the repetitions
// (--benchmark_repetitions=5) and fastest; the goal is <= 1.0.
// Before timing, each filter's output is compared with OpenCV's over the whole image: they
// must agree within 1e-5 (inputs in [0, 1], outputs up to ~5 for the random kernels; float32
// sums of up to 625 taps in another order differ by ~1e-6, and OpenCV rounds its Gaussian
// kernel to float), or both benchmarks of that filter fail.
#include <vw/Image/Filter.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelTypes.h>

#include "BenchImage.h"

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace {
using namespace vw;

constexpr int32 kSize = 4096;

struct Inputs {
  ImageView<float> gray, gray_out, k5;
  ImageView<PixelRGB<float>> rgb, rgb_out;
  std::vector<float> kx7, ky7;
#if VW_BENCH_HAVE_OPENCV
  cv::Mat mgray, mrgb, mgray_out, mrgb_out, k5_flipped, kx7_flipped, ky7_flipped;
#endif
  Inputs() : gray(kSize, kSize), gray_out(kSize, kSize), k5(5, 5), rgb(kSize, kSize), rgb_out(kSize, kSize) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f), w(-1.0f, 1.0f);
    for (float& v : gray) v = u(rng);
    for (auto& p : rgb) p = PixelRGB<float>(u(rng), u(rng), u(rng));
    for (float& v : k5) v = w(rng);
    for (int i = 0; i < 7; ++i) kx7.push_back(w(rng)), ky7.push_back(w(rng));
    std::fill(gray_out.begin(), gray_out.end(), 0.0f);  // first touch outside the timings
    std::fill(rgb_out.begin(), rgb_out.end(), PixelRGB<float>());
#if VW_BENCH_HAVE_OPENCV
    mgray = cv::Mat(kSize, kSize, CV_32F, gray.data());
    mrgb = cv::Mat(kSize, kSize, CV_32FC3, rgb.data());
    mgray_out = cv::Mat::zeros(kSize, kSize, CV_32F);
    mrgb_out = cv::Mat::zeros(kSize, kSize, CV_32FC3);
    cv::flip(cv::Mat(5, 5, CV_32F, k5.data()), k5_flipped, -1);
    kx7_flipped = cv::Mat(std::vector<float>(kx7.rbegin(), kx7.rend()), true);
    ky7_flipped = cv::Mat(std::vector<float>(ky7.rbegin(), ky7.rend()), true);
#endif
  }
};
Inputs& inputs() {
  static Inputs in;
  return in;
}

using vw::bench::set_threads;

void gauss_gray_vw(benchmark::State& s, int t) {
  set_threads(t);
  Inputs& in = inputs();
  for (auto _ : s) in.gray_out = gaussian_filter(in.gray, 3.0);
}
void gauss_rgb_vw(benchmark::State& s, int t) {
  set_threads(t);
  Inputs& in = inputs();
  for (auto _ : s) in.rgb_out = gaussian_filter(in.rgb, 3.0);
}
void conv5_vw(benchmark::State& s, int t) {
  set_threads(t);
  Inputs& in = inputs();
  for (auto _ : s) in.gray_out = convolution_filter(in.gray, in.k5);
}
void sep7_vw(benchmark::State& s, int t) {
  set_threads(t);
  Inputs& in = inputs();
  for (auto _ : s) in.gray_out = separable_convolution_filter(in.gray, in.kx7, in.ky7);
}

#if VW_BENCH_HAVE_OPENCV
int const kGaussSize = gaussian_kernel_size(3.0);  // 25, OpenCV's own choice for float
void gauss_gray_cv(benchmark::State& s, int t) {
  set_threads(t);
  Inputs& in = inputs();
  for (auto _ : s) cv::GaussianBlur(in.mgray, in.mgray_out, cv::Size(kGaussSize, kGaussSize), 3.0, 3.0, cv::BORDER_REPLICATE);
}
void gauss_rgb_cv(benchmark::State& s, int t) {
  set_threads(t);
  Inputs& in = inputs();
  for (auto _ : s) cv::GaussianBlur(in.mrgb, in.mrgb_out, cv::Size(kGaussSize, kGaussSize), 3.0, 3.0, cv::BORDER_REPLICATE);
}
void conv5_cv(benchmark::State& s, int t) {
  set_threads(t);
  Inputs& in = inputs();
  for (auto _ : s) cv::filter2D(in.mgray, in.mgray_out, CV_32F, in.k5_flipped, cv::Point(2, 2), 0, cv::BORDER_REPLICATE);
}
void sep7_cv(benchmark::State& s, int t) {
  set_threads(t);
  Inputs& in = inputs();
  for (auto _ : s)
    cv::sepFilter2D(in.mgray, in.mgray_out, CV_32F, in.kx7_flipped, in.ky7_flipped, cv::Point(3, 3), 0,
                    cv::BORDER_REPLICATE);
}
#endif

using BenchFn = void (*)(benchmark::State&, int);

#if VW_BENCH_HAVE_OPENCV
// Runs each pair once and records the largest difference between the outputs.
void check_against_opencv() {
  Inputs& in = inputs();
  set_threads(2);
  long const n = long(kSize) * kSize;
  auto gray_diff = [&] {
    float const* theirs = in.mgray_out.ptr<float>();
    return vw::bench::max_abs_difference(n, [&](long i) { return in.gray_out.data()[i]; }, [&](long i) { return theirs[i]; });
  };
  struct Pair { char const* key; BenchFn vw; bool rgb; };
  Pair const pairs[] = {{"gauss_gray", gauss_gray_vw, false}, {"gauss_rgb", gauss_rgb_vw, true},
                        {"conv5", conv5_vw, false}, {"sep7", sep7_vw, false}};
  for (Pair const& p : pairs) {
    if (p.rgb) {
      in.rgb_out = gaussian_filter(in.rgb, 3.0);
      cv::GaussianBlur(in.mrgb, in.mrgb_out, cv::Size(kGaussSize, kGaussSize), 3.0, 3.0, cv::BORDER_REPLICATE);
      float const* ours = reinterpret_cast<float const*>(in.rgb_out.data());
      float const* theirs = in.mrgb_out.ptr<float>();
      vw::bench::record_agreement(p.key, vw::bench::max_abs_difference(3 * n, [&](long i) { return ours[i]; }, [&](long i) { return theirs[i]; }), 1e-5);
      continue;
    }
    if (p.vw == gauss_gray_vw) {
      in.gray_out = gaussian_filter(in.gray, 3.0);
      cv::GaussianBlur(in.mgray, in.mgray_out, cv::Size(kGaussSize, kGaussSize), 3.0, 3.0, cv::BORDER_REPLICATE);
    } else if (p.vw == conv5_vw) {
      in.gray_out = convolution_filter(in.gray, in.k5);
      cv::filter2D(in.mgray, in.mgray_out, CV_32F, in.k5_flipped, cv::Point(2, 2), 0, cv::BORDER_REPLICATE);
    } else {
      in.gray_out = separable_convolution_filter(in.gray, in.kx7, in.ky7);
      cv::sepFilter2D(in.mgray, in.mgray_out, CV_32F, in.kx7_flipped, in.ky7_flipped, cv::Point(3, 3), 0,
                      cv::BORDER_REPLICATE);
    }
    vw::bench::record_agreement(p.key, gray_diff(), 1e-5);
  }
}
#endif

} // namespace

int main(int argc, char** argv) {
  struct Entry { char const* name; BenchFn fn; };
  std::vector<Entry> const entries = {
      {"gauss_gray/vw", gauss_gray_vw}, {"gauss_rgb/vw", gauss_rgb_vw},
      {"conv5/vw", conv5_vw},           {"sep7/vw", sep7_vw},
#if VW_BENCH_HAVE_OPENCV
      {"gauss_gray/cv", gauss_gray_cv}, {"gauss_rgb/cv", gauss_rgb_cv},
      {"conv5/cv", conv5_cv},           {"sep7/cv", sep7_cv},
#endif
  };
  for (auto const& e : entries)
    for (int threads : {1, 2})
      vw::bench::register_threaded(e.name, threads, vw::bench::checked(vw::bench::peer_check(e.name), e.fn));
  auto prepare = [] {
    inputs();  // allocate and fill before any timing
#if VW_BENCH_HAVE_OPENCV
    check_against_opencv();
#endif
  };
  return vw::bench::run_main(argc, argv, prepare, [](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-36s %9s %9s %8s %8s   %s\n", "ratio = time(vw) / time(OpenCV)", "vw_ms", "cv_ms", "median",
                "fastest", "goal");
    for (char const* what : {"gauss_gray", "gauss_rgb", "conv5", "sep7"})
      for (int t : {1, 2}) {
        char vw_name[64], cv_name[64], label[64];
        std::snprintf(vw_name, sizeof vw_name, "%s/vw/%dt", what, t);
        std::snprintf(cv_name, sizeof cv_name, "%s/cv/%dt", what, t);
        std::snprintf(label, sizeof label, "%s/%dt", what, t);
        if (auto const r = rep.ratio(vw_name, cv_name); r.ok())
          std::printf("%-36s %9.2f %9.2f %8.3f %8.3f   <= 1.0\n", label, r.num, r.den, r.median, r.fastest);
      }
  });
}
