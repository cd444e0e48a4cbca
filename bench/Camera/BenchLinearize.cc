// linearize_camera_transform of a 4096x4096 image (guide 15.1) against OpenCV's way of doing
// the same: cv::initUndistortRectifyMap + cv::remap, bilinear, zero borders, both at the
// same thread count. The lens is opencv-doc's left_intrinsics.yml calibration (5 Tsai
// coefficients) scaled to 4096 columns, its principal point moved down to the middle of the
// square image; OpenCV gets our linearized camera matrix as its new
// matrix, so both compute the same output.
//   vw             the whole call: linearize_camera (the fit), then the lazy transform
//                  rasterized into memory (its pixel map is computed per tile on the way)
//   cv_maps_remap  initUndistortRectifyMap (CV_32FC1 maps) + remap: the same work
//   cv_remap_only  remap with the maps precomputed (what OpenCV costs when the maps are reused)
// For uint8 gray and float32 images. Printed: the ratio time(vw) / time(OpenCV), medians of
// the repetitions and fastest; the goal is <= 1.2 against maps + remap.
// Before timing, both outputs are compared away from the border (64 px): they must agree
// within 2 grey levels for uint8 and 1 for float32 (OpenCV rounds source positions to 1/32
// px, and for uint8 interpolates in fixed point and rounds; on this texture that is up to 1
// level), or that type's benchmarks fail.
#include <vw/Camera/CameraTransform.h>
#include <vw/Camera/PinholeModel.h>
#include <vw/Core/Settings.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelTypes.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

namespace {
using namespace vw;
using namespace vw::camera;

constexpr int kSize = 4096;
constexpr double kScale = kSize / 640.0;  // the calibration is for 640x480

struct Lens {
  cv::Mat K, dist, new_K;
  PinholeModel model;
  Lens() {
    double const f = 535.91573396163199 * kScale, cu = 342.28315473308373 * kScale,
                 cv_ = 235.57082909788173 * kScale + (kSize - 480 * kScale) / 2;
    K = (cv::Mat_<double>(3, 3) << f, 0, cu, 0, f, cv_, 0, 0, 1);
    dist = (cv::Mat_<double>(5, 1) << -0.26637260909660682, -0.038588898922304653,
            0.0017831947042852964, -0.00028122100441115472, 0.23839153080878486);
    Vector<double> k(5);
    for (int i = 0; i < 5; ++i) k(i) = dist.at<double>(i);
    Matrix3x3 identity;
    identity.set_identity();
    model = PinholeModel(Vector3(), identity, f, f, cu, cv_, Vector3(1, 0, 0), Vector3(0, 1, 0),
                         Vector3(0, 0, 1), TsaiLensDistortion(k));
    PinholeModel const lin = linearize_camera(model, kSize, kSize);
    new_K = (cv::Mat_<double>(3, 3) << lin.focal_length()(0), 0, lin.point_offset()(0), 0,
             lin.focal_length()(1), lin.point_offset()(1), 0, 0, 1);
  }
};

Lens const& lens() {
  static Lens l;
  return l;
}

template <class T> struct Images {
  ImageView<T> image, out;
  cv::Mat cv_image, cv_out, map_x, map_y;
  Images() : image(kSize, kSize), out(kSize, kSize) {
    cv_image = cv::Mat(kSize, kSize, cv::DataType<T>::type);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> noise(0, 20);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x)
        cv_image.template at<T>(y, x) = image(x, y) = T(100 + 80 * std::sin(x * 0.02) * std::cos(y * 0.015) + noise(rng));
    cv::initUndistortRectifyMap(lens().K, lens().dist, cv::noArray(), lens().new_K,
                                cv::Size(kSize, kSize), CV_32FC1, map_x, map_y);
  }
};

template <class T> Images<T>& images() {
  static Images<T> im;
  return im;
}

template <class T> std::string check_key() {
  return std::string(sizeof(T) == 1 ? "uint8" : "float32") + " vw vs OpenCV (grey levels)";
}

template <class T> void run_vw(benchmark::State& s) {
  if (!vw::bench::agrees(s, check_key<T>())) return;
  Images<T>& im = images<T>();
  for (auto _ : s) {
    im.out = linearize_camera_transform(im.image, lens().model);
    benchmark::DoNotOptimize(im.out.data());
  }
}

template <class T> void run_cv(benchmark::State& s, bool with_maps) {
  if (!vw::bench::agrees(s, check_key<T>())) return;
  Images<T>& im = images<T>();
  for (auto _ : s) {
    if (with_maps)
      cv::initUndistortRectifyMap(lens().K, lens().dist, cv::noArray(), lens().new_K,
                                  cv::Size(kSize, kSize), CV_32FC1, im.map_x, im.map_y);
    cv::remap(im.cv_image, im.cv_out, im.map_x, im.map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    benchmark::DoNotOptimize(im.cv_out.data);
  }
}

// The two sides must agree: the largest difference away from the border, in grey levels
// (OpenCV rounds source positions to 1/32 pixel, so a few levels are expected on edges).
template <class T> void check() {
  Images<T>& im = images<T>();
  im.out = linearize_camera_transform(im.image, lens().model);
  cv::remap(im.cv_image, im.cv_out, im.map_x, im.map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
  double max_diff = 0, sum = 0;
  long n = 0;
  for (int y = 64; y < kSize - 64; y += 3)
    for (int x = 64; x < kSize - 64; x += 3) {
      double const d = std::abs(double(im.out(x, y)) - double(im.cv_out.template at<T>(y, x)));
      max_diff = std::max(max_diff, d);
      sum += d;
      ++n;
    }
  std::printf("%s: mean difference %.4f\n", check_key<T>().c_str(), sum / double(n));
  vw::bench::record_agreement(check_key<T>(), max_diff, sizeof(T) == 1 ? 2.0 : 1.0);
}

} // namespace

int main(int argc, char** argv) {
  int const threads = 2;
  vw_settings().set_default_num_threads(threads);
  cv::setNumThreads(threads);
  check<uint8>();
  check<float>();
  using vw::bench::register_timed;
  register_timed("uint8/vw", run_vw<uint8>);
  register_timed("uint8/cv_maps_remap", [](benchmark::State& s) { run_cv<uint8>(s, true); });
  register_timed("uint8/cv_remap_only", [](benchmark::State& s) { run_cv<uint8>(s, false); });
  register_timed("float32/vw", run_vw<float>);
  register_timed("float32/cv_maps_remap", [](benchmark::State& s) { run_cv<float>(s, true); });
  register_timed("float32/cv_remap_only", [](benchmark::State& s) { run_cv<float>(s, false); });
  return vw::bench::run_main(argc, argv, [] {}, [threads](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-40s %9s %9s %8s %8s   (%d threads)\n", "ratio = time(vw) / time(OpenCV)",
                "vw_ms", "cv_ms", "median", "fastest", threads);
    for (std::string t : {"uint8", "float32"})
      for (std::string peer : {"cv_maps_remap", "cv_remap_only"})
        if (auto const r = rep.ratio(t + "/vw", t + "/" + peer); r.ok())
          std::printf("%-40s %9.1f %9.1f %8.3f %8.3f\n", (t + " vs " + peer).c_str(), r.num, r.den, r.median,
                      r.fastest);
    std::printf("goal: <= 1.2 against maps + remap (the map computation included on both sides)\n");
  });
}
