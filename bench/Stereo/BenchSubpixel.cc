// Sub-pixel refinement (SubpixelView, <vw/Stereo/SubpixelView.h>) on a 512 x 512 synthetic
// pair, 2 threads, LoG(1.5) preprocessing and a 25 x 25 kernel (the guide's listing):
//   subpixel/vw_mode1..3      the whole image, every pixel refined
//   parabola/vw, parabola/cv  mode 1 against its OpenCV equivalent: GaussianBlur + Laplacian,
//                             then per pixel cv::matchTemplate(TM_SQDIFF) of the kernel over
//                             the 3 x 3 integer shifts around the input and the same
//                             least-squares paraboloid (OpenCV has no separate sub-pixel step;
//                             StereoSGBM's parabola is built into its cost volume)
//   affine/vw_mode2..3, affine/cv_ecc  modes 2 and 3 against cv::findTransformECC
//                             (MOTION_AFFINE, the closest OpenCV has to a per-pixel affine
//                             refinement) per pixel, on every 8th pixel of every 8th row
//                             (4096 pixels; ours with only those pixels valid)
// The pair: a smooth texture (plane waves of 6-20 px) with dx = 3.3 + 0.004 x, dy = 0.3 +
// 0.002 y (exact, the right image resampled analytically); the input is the true disparity
// rounded. Before timing, each pair's results are compared (mean |ours - peer| over both
// components) and each's mean error against the truth is printed.
#include <vw/Image/Algorithms.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelMask.h>
#include <vw/Image/Rasterize.h>
#include <vw/Stereo/Correlate.h>
#include <vw/Stereo/SubpixelView.h>

#include "BenchRatio.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {
using namespace vw;
using namespace vw::stereo;
using Disparity = ImageView<PixelMask<Vector2f>>;

constexpr int kSize = 512, kKernel = 25, kThreads = 2, kStep = 8;

struct Inputs {
  ImageView<float> left, right;
  Disparity input, sparse;  // sparse: valid on every kStep-th pixel of every kStep-th row only
  std::vector<Vector2f> truth;
  cv::Mat cv_left, cv_right;
};

Inputs& inputs() {
  static Inputs in = [] {
    Inputs in;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<double> kx, ky, ph;
    for (int k = 0; k < 14; ++k) {
      double const lambda = 6 + 14 * u(rng), theta = 2 * M_PI * u(rng);
      kx.push_back(2 * M_PI * std::cos(theta) / lambda);
      ky.push_back(2 * M_PI * std::sin(theta) / lambda);
      ph.push_back(2 * M_PI * u(rng));
    }
    auto f = [&](double x, double y) {
      double s = 0;
      for (std::size_t k = 0; k < kx.size(); ++k) s += std::sin(kx[k] * x + ky[k] * y + ph[k]);
      return float(0.5 + 0.08 * s);
    };
    double const c = 3.3, g = 0.004, e = 0.3, h = 0.002;
    in.left.set_size(kSize, kSize);
    in.right.set_size(kSize, kSize);
    in.input.set_size(kSize, kSize);
    in.sparse.set_size(kSize, kSize);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        in.left(x, y) = f(x, y);
        in.right(x, y) = f((x - c) / (1 + g), (y - e) / (1 + h));
        Vector2f const t(float(c + g * x), float(e + h * y));
        in.truth.push_back(t);
        in.input(x, y) = PixelMask<Vector2f>(Vector2f(std::round(t.x()), std::round(t.y())));
        in.sparse(x, y) = in.input(x, y);
        if (x % kStep || y % kStep) in.sparse(x, y).invalidate();
      }
    in.cv_left = cv::Mat(kSize, kSize, CV_32F, in.left.data()).clone();
    in.cv_right = cv::Mat(kSize, kSize, CV_32F, in.right.data()).clone();
    return in;
  }();
  return in;
}

Disparity ours(Disparity const& d, int mode) {
  Inputs const& in = inputs();
  Disparity out(kSize, kSize);
  rasterize(SubpixelView<LogStereoPreprocessingFilter>(d, in.left, in.right, kKernel, kKernel, true, true, mode,
                                                       LogStereoPreprocessingFilter(1.5)),
            out, RasterizeOptions{kThreads, Vector2i(), nullptr});
  return out;
}

/// OpenCV's LoG(1.5): the same 13-tap Gaussian and 3 x 3 Laplacian, replicated borders.
cv::Mat cv_log(cv::Mat const& im) {
  cv::Mat blurred, log;
  cv::GaussianBlur(im, blurred, cv::Size(13, 13), 1.5, 1.5, cv::BORDER_REPLICATE);
  cv::Laplacian(blurred, log, CV_32F, 1, 1, 0, cv::BORDER_REPLICATE);
  return log;
}

/// The padded copy OpenCV's per-pixel loops read, so every window is inside it.
constexpr int kPad = kKernel;
cv::Mat padded(cv::Mat const& im) {
  cv::Mat out;
  cv::copyMakeBorder(im, out, kPad, kPad, kPad, kPad, cv::BORDER_REPLICATE);
  return out;
}

/// Mode 1's computation with OpenCV: matchTemplate(TM_SQDIFF) over the 3 x 3 shifts, then
/// the paraboloid (the same closed form as ours).
Disparity cv_parabola() {
  Inputs const& in = inputs();
  cv::Mat const l = padded(cv_log(in.cv_left)), r = padded(cv_log(in.cv_right));
  Disparity out = copy(in.input);
  int const h = kKernel / 2;
  cv::parallel_for_(cv::Range(0, kSize), [&](cv::Range const& rows) {
    cv::Mat cost;
    for (int y = rows.start; y < rows.end; ++y)
      for (int x = 0; x < kSize; ++x) {
        Vector2f const d = in.input(x, y).child();
        int const ix = int(d.x()), iy = int(d.y());
        cv::Mat const tpl = l(cv::Rect(x - h + kPad, y - h + kPad, kKernel, kKernel));
        cv::Mat const search = r(cv::Rect(x + ix - 1 - h + kPad, y + iy - 1 - h + kPad, kKernel + 2, kKernel + 2));
        cv::matchTemplate(search, tpl, cost, cv::TM_SQDIFF);
        auto c = [&](int j, int i) { return double(cost.at<float>(j, i)); };
        double sum = 0, sx2 = 0, sy2 = 0;
        for (int j = 0; j < 3; ++j)
          for (int i = 0; i < 3; ++i) {
            sum += c(j, i);
            if (i != 1) sx2 += c(j, i);
            if (j != 1) sy2 += c(j, i);
          }
        double const a = sx2 / 2 - sum / 3, b = sy2 / 2 - sum / 3;
        double const cxy = (c(2, 2) + c(0, 0) - c(0, 2) - c(2, 0)) / 4;
        double const dx = (c(0, 2) + c(1, 2) + c(2, 2) - c(0, 0) - c(1, 0) - c(2, 0)) / 6;
        double const dy = (c(2, 0) + c(2, 1) + c(2, 2) - c(0, 0) - c(0, 1) - c(0, 2)) / 6;
        double const det = 4 * a * b - cxy * cxy;
        if (a > 0 && det > 0)
          out(x, y).child() = Vector2f(float(ix + std::clamp((cxy * dy - 2 * b * dx) / det, -1.0, 1.0)),
                                       float(iy + std::clamp((cxy * dx - 2 * a * dy) / det, -1.0, 1.0)));
      }
  });
  return out;
}

/// cv::findTransformECC (affine) per sampled pixel: the left kernel against the right
/// around the input disparity, 20 iterations at most or a step below 1e-3.
Disparity cv_ecc() {
  Inputs const& in = inputs();
  cv::Mat const l = padded(cv_log(in.cv_left)), r = padded(cv_log(in.cv_right));
  Disparity out = copy(in.sparse);
  int const h = kKernel / 2, m = 4;  // the right region: the kernel and m px around
  cv::TermCriteria const stop(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 20, 1e-3);
  cv::parallel_for_(cv::Range(0, kSize / kStep), [&](cv::Range const& rows) {
    for (int yy = rows.start; yy < rows.end; ++yy)
      for (int x = 0; x < kSize; x += kStep) {
        int const y = yy * kStep;
        Vector2f const d = in.input(x, y).child();
        int const ix = int(d.x()), iy = int(d.y());
        cv::Mat const tpl = l(cv::Rect(x - h + kPad, y - h + kPad, kKernel, kKernel));
        cv::Mat const region = r(cv::Rect(x + ix - h - m + kPad, y + iy - h - m + kPad, kKernel + 2 * m, kKernel + 2 * m));
        cv::Mat warp = (cv::Mat_<float>(2, 3) << 1, 0, m, 0, 1, m);
        try {
          cv::findTransformECC(tpl, region, warp, cv::MOTION_AFFINE, stop, cv::noArray(), 1);
          // The template's centre (h, h) lands at warp (h, h) in the region.
          float const cx = warp.at<float>(0, 0) * h + warp.at<float>(0, 1) * h + warp.at<float>(0, 2);
          float const cy = warp.at<float>(1, 0) * h + warp.at<float>(1, 1) * h + warp.at<float>(1, 2);
          out(x, y).child() = Vector2f(float(ix) + cx - float(h + m), float(iy) + cy - float(h + m));
        } catch (cv::Exception const&) {
          out(x, y).invalidate();  // did not converge
        }
      }
  });
  return out;
}

/// Mean |error| against the truth over the valid pixels at least `border` from the edge.
double truth_error(Disparity const& d, int border = kKernel) {
  double s = 0;
  long n = 0;
  for (int y = border; y < kSize - border; ++y)
    for (int x = border; x < kSize - border; ++x)
      if (d(x, y).valid()) {
        Vector2f const t = inputs().truth[std::size_t(y) * kSize + x];
        s += std::abs(d(x, y).child().x() - t.x()) + std::abs(d(x, y).child().y() - t.y());
        n += 2;
      }
  return n ? s / n : HUGE_VAL;
}

/// Mean |a - b| over the pixels valid in both, and the share of a's valid pixels b lacks.
double mean_difference(Disparity const& a, Disparity const& b, int border = kKernel) {
  double s = 0;
  long n = 0;
  for (int y = border; y < kSize - border; ++y)
    for (int x = border; x < kSize - border; ++x)
      if (a(x, y).valid() && b(x, y).valid()) {
        s += std::abs(a(x, y).child().x() - b(x, y).child().x()) + std::abs(a(x, y).child().y() - b(x, y).child().y());
        n += 2;
      }
  return n ? s / n : HUGE_VAL;
}

void prepare() {
  cv::setNumThreads(kThreads);
  inputs();
  Disparity const m1 = ours(inputs().input, 1), p1 = cv_parabola();
  Disparity const s2 = ours(inputs().sparse, 2), s3 = ours(inputs().sparse, 3), e = cv_ecc();
  std::printf("mean error against the truth (px): input %.4f, mode 1 %.4f, matchTemplate+parabola %.4f\n",
              truth_error(inputs().input), truth_error(m1), truth_error(p1));
  std::printf("on the %d-px sample: mode 2 %.4f, mode 3 %.4f, findTransformECC %.4f\n", (kSize / kStep) * (kSize / kStep),
              truth_error(s2), truth_error(s3), truth_error(e));
  // Mode 1 and its OpenCV twin compute the same costs from filters that differ in rounding.
  vw::bench::record_agreement("parabola (mean |vw - cv| px)", mean_difference(m1, p1), 0.01);
  vw::bench::record_agreement("affine mode 2 (mean |vw - ecc| px)", mean_difference(s2, e), 0.05);
  vw::bench::record_agreement("affine mode 3 (mean |vw - ecc| px)", mean_difference(s3, e), 0.05);
}

template <class Fn> void timed(benchmark::State& state, Fn fn) {
  for (auto _ : state) {
    Disparity out = fn();
    benchmark::DoNotOptimize(out.data());
  }
}

}  // namespace

int main(int argc, char** argv) {
  using vw::bench::checked;
  using vw::bench::register_timed;
  for (int mode : {1, 2, 3})
    register_timed("subpixel/vw_mode" + std::to_string(mode),
                   [mode](benchmark::State& s) { timed(s, [mode] { return ours(inputs().input, mode); }); });
  register_timed("parabola/vw", checked("parabola (mean |vw - cv| px)", [](benchmark::State& s) {
                   timed(s, [] { return ours(inputs().input, 1); });
                 }));
  register_timed("parabola/cv", checked("parabola (mean |vw - cv| px)", [](benchmark::State& s) { timed(s, cv_parabola); }));
  register_timed("affine/vw_mode2", checked("affine mode 2 (mean |vw - ecc| px)", [](benchmark::State& s) {
                   timed(s, [] { return ours(inputs().sparse, 2); });
                 }));
  register_timed("affine/vw_mode3", checked("affine mode 3 (mean |vw - ecc| px)", [](benchmark::State& s) {
                   timed(s, [] { return ours(inputs().sparse, 3); });
                 }));
  register_timed("affine/cv_ecc", checked("affine mode 2 (mean |vw - ecc| px)", [](benchmark::State& s) { timed(s, cv_ecc); }));
  return vw::bench::run_main(argc, argv, prepare, [](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-40s %9s %9s %8s %8s\n", "ratio = time(vw) / time(OpenCV), 2t", "vw_ms", "cv_ms", "median", "fastest");
    for (auto [num, den] : {std::pair{"parabola/vw", "parabola/cv"}, std::pair{"affine/vw_mode2", "affine/cv_ecc"},
                            std::pair{"affine/vw_mode3", "affine/cv_ecc"}})
      if (auto const r = rep.ratio(num, den); r.ok())
        std::printf("%-40s %9.2f %9.2f %8.3f %8.3f\n", (std::string(num) + " / " + den).c_str(), r.num, r.den, r.median,
                    r.fastest);
    for (int mode : {1, 2, 3}) {
      std::string const name = "subpixel/vw_mode" + std::to_string(mode);
      if (double const t = rep.time(name); t > 0)
        std::printf("%-40s %9.2f ms, %.2f us per pixel\n", name.c_str(), t, 1e3 * t / (double(kSize) * kSize));
    }
  });
}
