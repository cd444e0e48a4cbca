// Homography RANSAC on 700 matches with 40 % outliers (inliers with 0.5-pixel noise,
// outliers at least 30 pixels off), one thread:
//   vw   RandomSampleConsensus<HomographyFittingFunctor, InterestPointErrorMetric>: adaptive
//        stop at confidence 0.999, then refits (DLT + Levenberg-Marquardt) while the inliers grow
//   cv   cv::findHomography(RANSAC) with the same threshold (3 px) and confidence, its own
//        Levenberg-Marquardt refinement included
// Each program's result is checked before timing: both must map the image within 1 pixel of
// the true homography, and ours must find the true inlier set. Ratios are time(vw) /
// time(OpenCV), of the medians (--benchmark_repetitions=5) and of the fastest repetitions.
#include <vw/Math/Geometry.h>
#include <vw/Math/RANSAC.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {
using namespace vw;

constexpr std::size_t kMatches = 700;
constexpr double kOutliers = 0.4, kSigma = 0.5, kThreshold = 3.0, kConfidence = 0.999;

Matrix3x3 truth() { return Matrix3x3(0.95, -0.22, 48.0, 0.18, 1.05, -31.0, 2.1e-4, -1.3e-4, 1.0); }

Vector3 map_point(Matrix3x3 const& H, Vector3 const& p) {
  Vector3 const q = H * p;
  return Vector3(q(0) / q(2), q(1) / q(2), 1.0);
}

struct Inputs {
  std::vector<Vector3> p1, p2;
  std::vector<cv::Point2f> c1, c2;
  std::vector<int> inliers;  // the true ones, ascending
  Inputs() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(0, 640), uy(0, 480), ox(-20, 660), oy(-20, 500);
    std::normal_distribution<double> noise(0, kSigma);
    std::bernoulli_distribution outlier(kOutliers);
    for (std::size_t i = 0; i < kMatches; ++i) {
      Vector3 const a(ux(rng), uy(rng), 1.0), t = map_point(truth(), a);
      Vector3 b(t(0) + noise(rng), t(1) + noise(rng), 1.0);
      if (outlier(rng)) {
        do b = Vector3(ox(rng), oy(rng), 1.0);
        while (std::hypot(b(0) - t(0), b(1) - t(1)) < 30);
      } else {
        inliers.push_back(int(i));
      }
      p1.push_back(a), p2.push_back(b);
      c1.emplace_back(float(a(0)), float(a(1)));
      c2.emplace_back(float(b(0)), float(b(1)));
    }
  }
};
Inputs& inputs() {
  static Inputs in;
  return in;
}

using Ransac = math::RandomSampleConsensus<math::HomographyFittingFunctor, math::InterestPointErrorMetric>;
Ransac make_ransac() {
  Ransac r(math::HomographyFittingFunctor(), math::InterestPointErrorMetric(), kThreshold);
  r.set_confidence(kConfidence);
  return r;
}

cv::Mat cv_fit(Inputs const& in, cv::Mat* mask = nullptr) {
  cv::Mat m;
  return cv::findHomography(in.c1, in.c2, cv::RANSAC, kThreshold, mask ? *mask : m, 2000, kConfidence);
}

// The largest distance between the images of a 640 x 480 grid under H and under the truth.
double error_vs_truth(Matrix3x3 const& H) {
  double worst = 0;
  for (double y = 0; y <= 480; y += 20)
    for (double x = 0; x <= 640; x += 20) {
      Vector3 const a = map_point(H, Vector3(x, y, 1)), b = map_point(truth(), Vector3(x, y, 1));
      worst = std::max(worst, std::hypot(a(0) - b(0), a(1) - b(1)));
    }
  return worst;
}

void prepare() {
  Inputs& in = inputs();
  math::RANSACResult const r = make_ransac().run(in.p1, in.p2);
  cv::Mat mask;
  cv::Mat const h = cv_fit(in, &mask);
  Matrix3x3 H;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) H(i, j) = h.at<double>(i, j);
  int const cv_inliers = cv::countNonZero(mask);
  std::printf("true inliers %zu of %zu; vw: %zu inliers after %d samples; OpenCV: %d inliers\n",
              in.inliers.size(), kMatches, r.inliers.size(), r.iterations, cv_inliers);
  bench::record_agreement("ransac/vw vs truth (px)", error_vs_truth(Matrix3x3(r.H)), 1.0);
  bench::record_agreement("ransac/cv vs truth (px)", error_vs_truth(H), 1.0);
  bench::record_agreement("ransac/vw inliers vs truth (count)",
                          r.inliers == in.inliers ? 0.0 : double(kMatches), 0.0);
}

void vw_ransac(benchmark::State& state) {
  if (!bench::agrees(state, "ransac/vw vs truth (px)")) return;
  Inputs& in = inputs();
  Ransac const ransac = make_ransac();
  for (auto _ : state) benchmark::DoNotOptimize(ransac(in.p1, in.p2));
}

void cv_ransac(benchmark::State& state) {
  if (!bench::agrees(state, "ransac/cv vs truth (px)")) return;
  cv::setNumThreads(1);
  Inputs& in = inputs();
  for (auto _ : state) benchmark::DoNotOptimize(cv_fit(in));
}

} // namespace

int main(int argc, char** argv) {
  bench::register_timed("ransac_homography/vw", vw_ransac, benchmark::kMicrosecond);
  bench::register_timed("ransac_homography/cv", cv_ransac, benchmark::kMicrosecond);
  return bench::run_main(argc, argv, prepare, [](bench::RatioReporter const& rep) {
    std::printf("\n%-36s %9s %9s %8s %8s\n", "ratio = time(vw) / time(OpenCV)", "vw_us", "cv_us",
                "median", "fastest");
    if (auto const r = rep.ratio("ransac_homography/vw", "ransac_homography/cv"); r.ok())
      std::printf("%-36s %9.1f %9.1f %8.3f %8.3f\n", "homography, 700 matches, 40 % out", r.num,
                  r.den, r.median, r.fastest);
  });
}
