// Frequency-domain processing, in one process, at 1 and 2 threads:
//   fft   fft (full complex spectrum) and rfft (half spectrum) of a 4096x4096 float image vs
//         cv::dft with DFT_COMPLEX_OUTPUT and with its packed real output
//   conv  fft_convolution_filter of a 2048x2048 float image with 15x15, 31x31 and 63x63
//         kernels vs cv::filter2D (replicated border; OpenCV itself switches to the DFT for
//         large kernels) and vs a vectorized spatial loop over raw rows (one multiply-add per
//         tap per pixel: what a spatial convolution_filter costs at best), threaded in the
//         same bands of rows on the same pool. "vw_tiles256" rasterizes in 256-row tiles
//         instead of the default 64K-pixel ones (32 rows here).
// The table at the end gives vw time / peer time (medians and fastest of the repetitions) and
// the calibration of fft_convolution_is_faster: ns per tap of the spatial loop and ns per
// cost unit of the FFT route.
// Before timing, each vw result is compared with OpenCV's, or its benchmarks (and OpenCV's)
// fail: the spectra within 1e-5 ||x||_2 per bin (float32 FFT rounding grows as about
// eps log2(N) ||x||_2, 3e-3 here, i.e. 1.4e-6 ||x||_2; rfft against the first half of
// cv::dft's complex output), the convolutions within 1e-5 (outputs ~0.5; the FFT route's
// float32 rounding is ~1e-6). The spatial loop is a calibration, not a peer: not checked.
#include <vw/Core/ThreadPool.h>
#include <vw/Image/FFT.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Rasterize.h>

#include "BenchImage.h"  // with OpenCV: this program is built only with it

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace {
using namespace vw;

constexpr int32 kFftSize = 4096;
constexpr int32 kConvSize = 2048;
constexpr int kKernelSizes[] = {15, 31, 63};

ImageView<float> random_image(int32 cols, int32 rows, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> dist(0.f, 1.f);
  ImageView<float> im(cols, rows);
  for (float& v : im) v = dist(gen);
  return im;
}
cv::Mat as_mat(ImageView<float> const& im) { return cv::Mat(im.rows(), im.cols(), CV_32F, im.data()); }

using vw::bench::set_threads;

struct FftInputs {
  ImageView<float> image = random_image(kFftSize, kFftSize, 1);
  cv::Mat mat = as_mat(image).clone(), out;
};
FftInputs& fft_inputs() {
  static FftInputs in;
  return in;
}

struct ConvInputs {
  ImageView<float> image = random_image(kConvSize, kConvSize, 2), out{kConvSize, kConvSize};
  cv::Mat mat = as_mat(image).clone(), cv_out;
  std::vector<ImageView<float>> kernels;
  ConvInputs() {
    std::mt19937 gen(3);
    std::uniform_real_distribution<float> dist(0.f, 1.f);
    for (int k : kKernelSizes) {
      ImageView<float> kernel(k, k);
      for (float& v : kernel) v = dist(gen) / float(k * k);
      kernels.push_back(kernel);
    }
  }
};
ConvInputs& conv_inputs() {
  static ConvInputs in;
  return in;
}

void fft_vw(benchmark::State& s, int threads) {
  set_threads(threads);
  auto& in = fft_inputs();
  for (auto _ : s) benchmark::DoNotOptimize(fft(in.image).data());
}
void rfft_vw(benchmark::State& s, int threads) {
  set_threads(threads);
  auto& in = fft_inputs();
  for (auto _ : s) benchmark::DoNotOptimize(rfft(in.image).data());
}
void fft_cv(benchmark::State& s, int threads) {
  set_threads(threads);
  auto& in = fft_inputs();
  for (auto _ : s) {
    cv::dft(in.mat, in.out, cv::DFT_COMPLEX_OUTPUT);
    benchmark::DoNotOptimize(in.out.data);
  }
}
void rfft_cv(benchmark::State& s, int threads) {
  set_threads(threads);
  auto& in = fft_inputs();
  for (auto _ : s) {
    cv::dft(in.mat, in.out);  // packed (CCS) half spectrum
    benchmark::DoNotOptimize(in.out.data);
  }
}

void conv_vw(benchmark::State& s, int threads, int ki, int32 tile_rows) {
  set_threads(threads);
  auto& in = conv_inputs();
  auto const view = fft_convolution_filter(in.image, in.kernels[ki]);
  for (auto _ : s) {
    rasterize(view, in.out, RasterizeOptions{threads, Vector2i(0, tile_rows)});
    benchmark::DoNotOptimize(in.out.data());
  }
}
void conv_cv(benchmark::State& s, int threads, int ki) {
  set_threads(threads);
  auto& in = conv_inputs();
  ImageView<float> const& k = in.kernels[ki];
  cv::Mat flipped;
  cv::flip(as_mat(k), flipped, -1);  // filter2D correlates: flip for a convolution
  cv::Point const anchor(k.cols() - 1 - k.cols() / 2, k.rows() - 1 - k.rows() / 2);
  for (auto _ : s) {
    cv::filter2D(in.mat, in.cv_out, CV_32F, flipped, anchor, 0, cv::BORDER_REPLICATE);
    benchmark::DoNotOptimize(in.cv_out.data);
  }
}
/// The spatial reference: the edge-replicated input padded once, then per output row one
/// vectorized multiply-add sweep per kernel tap.
void conv_spatial(benchmark::State& s, int threads, int ki) {
  auto& in = conv_inputs();
  ImageView<float> const& k = in.kernels[ki];
  int32 const kc = k.cols(), kr = k.rows(), pw = kConvSize + kc - 1;
  cv::Mat padded;
  cv::copyMakeBorder(in.mat, padded, kr - 1 - kr / 2, kr / 2, kc - 1 - kc / 2, kc / 2, cv::BORDER_REPLICATE);
  constexpr int32 band = 32;
  for (auto _ : s) {
    parallel_for(std::size_t(kConvSize / band), [&](std::size_t t) {
      for (int32 y = int32(t) * band; y < int32(t + 1) * band; ++y) {
        float* __restrict out = &in.out(0, y);
        std::fill_n(out, kConvSize, 0.f);
        for (int32 v = 0; v < kr; ++v) {
          float const* __restrict row = padded.ptr<float>(y + v);
          for (int32 u = 0; u < kc; ++u) {
            float const w = k(kc - 1 - u, kr - 1 - v);
            float const* __restrict src = row + u;
            for (int32 x = 0; x < kConvSize; ++x) out[x] += w * src[x];
          }
        }
      }
    }, threads);
    benchmark::DoNotOptimize(in.out.data());
  }
  (void)pw;
}

// The agreement checks, one per pair of benchmarks.
void check_against_opencv() {
  set_threads(2);
  auto& f = fft_inputs();
  double norm2 = 0;
  for (float v : f.image) norm2 += double(v) * v;
  double const scale = std::sqrt(norm2);
  cv::Mat full;
  cv::dft(f.mat, full, cv::DFT_COMPLEX_OUTPUT);
  auto spectrum_diff = [&](ImageView<std::complex<float>> const& ours) {
    double worst = 0;
    for (int32 y = 0; y < ours.rows(); ++y)
      for (int32 x = 0; x < ours.cols(); ++x) {
        cv::Vec2f const t = full.at<cv::Vec2f>(y, x);
        worst = std::max(worst, double(std::abs(ours(x, y) - std::complex<float>(t[0], t[1]))));
      }
    return worst / scale;
  };
  vw::bench::record_agreement("fft4096 fft vs cv::dft (/ ||x||_2)", spectrum_diff(fft(f.image)), 1e-5);
  vw::bench::record_agreement("fft4096 rfft vs cv::dft (/ ||x||_2)", spectrum_diff(rfft(f.image)), 1e-5);
  auto& c = conv_inputs();
  for (int ki = 0; ki < 3; ++ki) {
    ImageView<float> const& k = c.kernels[ki];
    rasterize(fft_convolution_filter(c.image, k), c.out, RasterizeOptions{2});
    cv::Mat flipped, theirs;
    cv::flip(as_mat(k), flipped, -1);
    cv::filter2D(c.mat, theirs, CV_32F, flipped, cv::Point(k.cols() - 1 - k.cols() / 2, k.rows() - 1 - k.rows() / 2),
                 0, cv::BORDER_REPLICATE);
    float const* t = theirs.ptr<float>();
    vw::bench::record_agreement("conv2048_k" + std::to_string(kKernelSizes[ki]) + " vs cv::filter2D",
                                vw::bench::max_abs_difference(long(kConvSize) * kConvSize,
                                                              [&](long i) { return c.out.data()[i]; },
                                                              [&](long i) { return t[i]; }),
                                1e-5);
  }
}

} // namespace

int main(int argc, char** argv) {
  for (int threads : {1, 2}) {
    // reg(name, check, fn, args...): fn(state, args...) as "name/<threads>t", after the
    // agreement check `check` (none when empty).
    auto reg = [threads](std::string const& name, std::string const& check, auto fn, auto... args) {
      return vw::bench::register_timed(vw::bench::threads_name(name.c_str(), threads),
                                       [body = vw::bench::checked(check, fn), args...](benchmark::State& s) {
                                         body(s, args...);
                                       });
    };
    std::string const kFft = "fft4096 fft vs cv::dft (/ ||x||_2)", kRfft = "fft4096 rfft vs cv::dft (/ ||x||_2)";
    reg("fft4096/vw_fft", kFft, fft_vw, threads);
    reg("fft4096/cv_dft_complex", kFft, fft_cv, threads);
    reg("fft4096/vw_rfft", kRfft, rfft_vw, threads);
    reg("fft4096/cv_dft_packed", kRfft, rfft_cv, threads);
    for (int ki = 0; ki < 3; ++ki) {
      std::string const k = "conv2048_k" + std::to_string(kKernelSizes[ki]), key = k + " vs cv::filter2D";
      reg(k + "/vw_fft", key, conv_vw, threads, ki, 0);
      reg(k + "/vw_fft_tiles256", key, conv_vw, threads, ki, 256);
      reg(k + "/cv_filter2D", key, conv_cv, threads, ki);
      reg(k + "/spatial_loop", "", conv_spatial, threads, ki)->Iterations(1);
    }
  }
  auto prepare = [] {
    fft_inputs();
    conv_inputs();
    check_against_opencv();
  };
  return vw::bench::run_main(argc, argv, prepare, [](vw::bench::RatioReporter const& rep) {
    auto line = [&](std::string const& what, std::string const& x, std::string const& y) {
      if (auto const r = rep.ratio(x, y); r.ok())
        std::printf("%-46s %9.2f %9.2f %8.3f %8.3f\n", what.c_str(), r.num, r.den, r.median, r.fastest);
    };
    std::printf("\n%-46s %9s %9s %8s %8s\n", "ratio = time(vw) / time(peer)", "vw_ms", "peer_ms", "median", "fastest");
    for (int t : {1, 2}) {
      char suffix[8];  // "/1t" (snprintf: GCC 12 warns falsely (-Wrestrict) on "/" + std::to_string(t))
      std::snprintf(suffix, sizeof suffix, "/%dt", t);
      std::string const T = suffix;
      line("fft 4096^2 vs cv::dft complex" + T, "fft4096/vw_fft" + T, "fft4096/cv_dft_complex" + T);
      line("rfft 4096^2 vs cv::dft packed" + T, "fft4096/vw_rfft" + T, "fft4096/cv_dft_packed" + T);
      for (int k : kKernelSizes) {
        std::string const c = "conv2048_k" + std::to_string(k);
        line(c + " fft vs cv::filter2D" + T, c + "/vw_fft" + T, c + "/cv_filter2D" + T);
        line(c + " fft(256-row tiles) vs filter2D" + T, c + "/vw_fft_tiles256" + T, c + "/cv_filter2D" + T);
        line(c + " fft vs spatial loop" + T, c + "/vw_fft" + T, c + "/spatial_loop" + T);
      }
    }
    // Calibration of the cost model, single-threaded: the spatial loop's ns per tap per pixel
    // and the FFT route's ns per cost unit (default tiles: 64K pixels = 32 rows of 2048).
    std::printf("\ncalibration (1 thread)        ns/tap(spatial)  ns/unit(fft, default tiles)\n");
    for (int k : kKernelSizes) {
      std::string const c = "conv2048_k" + std::to_string(k);
      double const spatial_ms = rep.min_time(c + "/spatial_loop/1t"), fft_ms = rep.min_time(c + "/vw_fft/1t");
      double const taps = double(kConvSize) * kConvSize * k * k;
      double const units = detail::fft_convolution_cost(k, k, kConvSize, 32) * (kConvSize / 32);
      std::printf("k=%-3d                         %10.4f       %10.4f   (model says fft faster: %s)\n", k,
                  spatial_ms * 1e6 / taps, fft_ms * 1e6 / units,
                  fft_convolution_is_faster(k, k, kConvSize, 32) ? "yes" : "no");
    }
  });
}
