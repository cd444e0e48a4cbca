// Warps of a 4096x4096 float32 image at 1 and 2 threads, next to OpenCV:
//   h  a homography (a 12 degree rotation with some perspective), bilinear and bicubic, zero
//      borders, into a reused destination: transform(im, HomographyTransform(H)) vs
//      cv::warpPerspective(WARP_INVERSE_MAP, BORDER_CONSTANT). (OpenCV rounds positions to
//      1/32 pixel and interpolates with fixed tables; vw interpolates at the exact position.)
//   f  the fused chain gaussian_filter(crop(transform(im, H), bbox), 2) * 0.5 + 0.1 rasterized
//      once, vs OpenCV step by step (warpPerspective, ROI, GaussianBlur, convertTo with scale
//      and offset); built when <vw/Image/Filter.h> is there.
// Ratios are time(vw) / time(OpenCV) of the medians (--benchmark_repetitions=5) and of the
// fastest repetitions.
// Before timing, each pair's outputs are compared at the output pixels whose source position
// is at least 3 px inside the image (the borders blend with zero differently): bilinear
// within 1.5 grey levels (of 0..255: OpenCV rounds positions to 1/32 px, i.e. weights off by
// up to 1/64 per axis, on a texture of up to ~34 levels per pixel: ~1.1), bicubic within 2
// (its fixed-point weight tables as well), the chain (blurred after the warp) within 1, or
// that pair's benchmarks fail. Measured: 0.87, 0.95, 0.06.
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/Transform.h>
#if __has_include(<vw/Image/Filter.h>)
#include <vw/Image/Filter.h>
#define VW_BENCH_HAVE_FILTER 1
#endif

#include "BenchImage.h"

#include <algorithm>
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
  ImageView<float> src, dst, small_dst;
  Matrix3x3 H;           // forward
  Matrix3x3 M;           // reverse (OpenCV's WARP_INVERSE_MAP matrix)
  BBox2i bbox{512, 512, 3072, 3072};
#if VW_BENCH_HAVE_OPENCV
  cv::Mat msrc, mdst, mtmp, mblur, mout;
  cv::Matx33d cM;
#endif
  Inputs() : src(kSize, kSize), dst(kSize, kSize), small_dst(3072, 3072) {
    // A smooth picture with some texture: values in [0, 255].
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 32.0f);
    for (int32 y = 0; y < kSize; ++y)
      for (int32 x = 0; x < kSize; ++x)
        src(x, y) = 110.0f + 80.0f * std::sin(x * 0.013f) * std::cos(y * 0.021f) + u(rng);
    double const a = 12 * M_PI / 180, c = std::cos(a), s = std::sin(a), cx = kSize / 2.0, cy = kSize / 2.0;
    H = Matrix3x3(c, -s, cx - c * cx + s * cy, s, c, cy - s * cx - c * cy, 2e-5, -1e-5, 1.0);
    M = inverse(H);
    std::fill(dst.begin(), dst.end(), 0.0f);
    std::fill(small_dst.begin(), small_dst.end(), 0.0f);
#if VW_BENCH_HAVE_OPENCV
    msrc = cv::Mat(kSize, kSize, CV_32F);
    std::memcpy(msrc.ptr<float>(), src.data(), sizeof(float) * kSize * kSize);
    mdst = cv::Mat::zeros(kSize, kSize, CV_32F);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) cM(i, j) = M(i, j);
#endif
  }
};
Inputs& inputs() {
  static Inputs in;
  return in;
}

template <class InterpT> void h_vw(benchmark::State& state, int threads) {
  Inputs& in = inputs();
  RasterizeOptions opt;
  opt.num_threads = threads;
  auto view = transform(in.src, HomographyTransform(in.H), ZeroEdgeExtension(), InterpT());
  for (auto _ : state) {
    rasterize(view, in.dst, opt);
    benchmark::ClobberMemory();
  }
}

#if VW_BENCH_HAVE_OPENCV
void h_cv(benchmark::State& state, int threads, int interp) {
  Inputs& in = inputs();
  cv::setNumThreads(threads);
  for (auto _ : state) {
    cv::warpPerspective(in.msrc, in.mdst, in.cM, in.msrc.size(), interp | cv::WARP_INVERSE_MAP,
                        cv::BORDER_CONSTANT, cv::Scalar(0));
    benchmark::ClobberMemory();
  }
}
#endif

#if VW_BENCH_HAVE_FILTER
void f_vw(benchmark::State& state, int threads) {
  Inputs& in = inputs();
  RasterizeOptions opt;
  opt.num_threads = threads;
  auto chain = gaussian_filter(crop(transform(in.src, HomographyTransform(in.H)), in.bbox), 2.0) * 0.5f + 0.1f;
  for (auto _ : state) {
    rasterize(chain, in.small_dst, opt);
    benchmark::ClobberMemory();
  }
}
#if VW_BENCH_HAVE_OPENCV
void f_cv(benchmark::State& state, int threads) {
  Inputs& in = inputs();
  cv::setNumThreads(threads);
  // The same kernel size as gaussian_filter's automatic one for sigma 2 (17), and the same
  // border: the crop replicated (BORDER_ISOLATED: not the warped pixels around the ROI).
  int const ksize = gaussian_kernel_size(2.0);
  cv::Rect const roi(in.bbox.min().x(), in.bbox.min().y(), in.bbox.width(), in.bbox.height());
  for (auto _ : state) {
    cv::warpPerspective(in.msrc, in.mtmp, in.cM, in.msrc.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                        cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::GaussianBlur(in.mtmp(roi), in.mblur, cv::Size(ksize, ksize), 2.0, 2.0,
                     cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
    in.mblur.convertTo(in.mout, CV_32F, 0.5, 0.1);
    benchmark::ClobberMemory();
  }
}
#endif
#endif

using BenchFn = void (*)(benchmark::State&, int);

#if VW_BENCH_HAVE_OPENCV
// The largest |ours - theirs| over output pixels (x, y) (at `offset` in the output plane)
// whose source position is 3 px or more inside the source.
double interior_difference(ImageView<float> const& ours, cv::Mat const& theirs, Vector2i offset) {
  Inputs& in = inputs();
  double worst = 0;
  for (int32 y = 0; y < ours.rows(); ++y)
    for (int32 x = 0; x < ours.cols(); ++x) {
      double const X = x + offset[0], Y = y + offset[1];
      double const w = in.M(2, 0) * X + in.M(2, 1) * Y + in.M(2, 2);
      double const sx = (in.M(0, 0) * X + in.M(0, 1) * Y + in.M(0, 2)) / w;
      double const sy = (in.M(1, 0) * X + in.M(1, 1) * Y + in.M(1, 2)) / w;
      if (sx < 3 || sy < 3 || sx > kSize - 4 || sy > kSize - 4) continue;
      worst = std::max(worst, double(std::abs(ours(x, y) - theirs.at<float>(y, x))));
    }
  return worst;
}

void check_against_opencv() {
  Inputs& in = inputs();
  RasterizeOptions opt;
  opt.num_threads = 2;
  cv::setNumThreads(2);
  rasterize(transform(in.src, HomographyTransform(in.H), ZeroEdgeExtension(), BilinearInterpolation()), in.dst, opt);
  cv::warpPerspective(in.msrc, in.mdst, in.cM, in.msrc.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                      cv::BORDER_CONSTANT, cv::Scalar(0));
  vw::bench::record_agreement("h_bilinear", interior_difference(in.dst, in.mdst, Vector2i()), 1.5);
  rasterize(transform(in.src, HomographyTransform(in.H), ZeroEdgeExtension(), BicubicInterpolation()), in.dst, opt);
  cv::warpPerspective(in.msrc, in.mdst, in.cM, in.msrc.size(), cv::INTER_CUBIC | cv::WARP_INVERSE_MAP,
                      cv::BORDER_CONSTANT, cv::Scalar(0));
  vw::bench::record_agreement("h_bicubic", interior_difference(in.dst, in.mdst, Vector2i()), 2.0);
#if VW_BENCH_HAVE_FILTER
  rasterize(gaussian_filter(crop(transform(in.src, HomographyTransform(in.H)), in.bbox), 2.0) * 0.5f + 0.1f,
            in.small_dst, opt);
  int const ksize = gaussian_kernel_size(2.0);
  cv::Rect const roi(in.bbox.min().x(), in.bbox.min().y(), in.bbox.width(), in.bbox.height());
  cv::warpPerspective(in.msrc, in.mtmp, in.cM, in.msrc.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                      cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::GaussianBlur(in.mtmp(roi), in.mblur, cv::Size(ksize, ksize), 2.0, 2.0, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  in.mblur.convertTo(in.mout, CV_32F, 0.5, 0.1);
  vw::bench::record_agreement("f_chain", interior_difference(in.small_dst, in.mout, in.bbox.min()), 1.0);
#endif
}
#endif

} // namespace

int main(int argc, char** argv) {
  struct Entry { char const* name; BenchFn fn; };
  std::vector<Entry> const entries = {
      {"h_bilinear/vw", h_vw<BilinearInterpolation>},
#if VW_BENCH_HAVE_OPENCV
      {"h_bilinear/cv_warpPerspective", [](benchmark::State& s, int t) { h_cv(s, t, cv::INTER_LINEAR); }},
#endif
      {"h_bicubic/vw", h_vw<BicubicInterpolation>},
#if VW_BENCH_HAVE_OPENCV
      {"h_bicubic/cv_warpPerspective", [](benchmark::State& s, int t) { h_cv(s, t, cv::INTER_CUBIC); }},
#endif
#if VW_BENCH_HAVE_FILTER
      {"f_chain/vw_fused", f_vw},
#if VW_BENCH_HAVE_OPENCV
      {"f_chain/cv_step_by_step", f_cv},
#endif
#endif
  };
  for (auto const& e : entries)
    for (int threads : {1, 2})
      vw::bench::register_threaded(e.name, threads, vw::bench::checked(vw::bench::peer_check(e.name), e.fn));
  auto prepare = [] {
    inputs();
#if VW_BENCH_HAVE_OPENCV
    check_against_opencv();
#endif
  };
  return vw::bench::run_main(argc, argv, prepare, [](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-40s %9s %9s %8s %8s   %s\n", "ratio = time(vw) / time(OpenCV)", "vw_ms", "cv_ms", "median",
                "fastest", "goal");
    // (Names built with snprintf: GCC 12 warns falsely (-Wrestrict) on string temporaries.)
    for (int t : {1, 2}) {
      struct Row { char const *what, *vw, *cv, *goal; };
      Row const rows[] = {{"homography bilinear", "h_bilinear/vw", "h_bilinear/cv_warpPerspective", "<= 1.2"},
                          {"homography bicubic", "h_bicubic/vw", "h_bicubic/cv_warpPerspective", "<= 1.2"},
                          {"fused chain", "f_chain/vw_fused", "f_chain/cv_step_by_step", "< 1 (report)"}};
      for (Row const& row : rows) {
        char what[64], vw_name[64], cv_name[64];
        std::snprintf(what, sizeof what, "%s/%dt", row.what, t);
        std::snprintf(vw_name, sizeof vw_name, "%s/%dt", row.vw, t);
        std::snprintf(cv_name, sizeof cv_name, "%s/%dt", row.cv, t);
        if (auto const r = rep.ratio(vw_name, cv_name); r.ok())
          std::printf("%-40s %9.2f %9.2f %8.3f %8.3f   %s\n", what, r.num, r.den, r.median, r.fastest, row.goal);
      }
    }
  });
}
