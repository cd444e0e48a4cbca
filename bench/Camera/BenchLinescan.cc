// Throughput of the linescan models on 10000 points each (single thread):
//   linear/point_to_pixel     LinearPushbroomModel, closed form
//   linear/pixel_to_vector
//   orbit/point_to_pixel      OrbitingPushbroomModel (Mars orbit, Hermite + slerp), the
//                             bracketed Brent time solve of LinescanModel
//   orbit/pixel_to_vector
//   cv/projectPoints          OpenCV has no pushbroom model: cv::projectPoints of a
//                             distortion-free pinhole on the same number of points, the cost
//                             of a frame camera's projection, as the reference.
// Prints points/s and time(model) / time(projectPoints) of the medians
// (--benchmark_repetitions=5) and of the fastest repetitions: how much the time solve costs
// next to a frame camera.
// Every point is built on the ray of a random pixel, and the pinhole's points so that it
// images them at that same pixel: before timing, the models' point_to_pixel and OpenCV's
// projectPoints must give the same pixels within 1e-6 px (the time solve's tolerance is
// 1e-10 lines; the rest is rounding at ranges of 2e5 m), or the point_to_pixel benchmarks
// and OpenCV's fail. pixel_to_vector has no OpenCV counterpart (a cost, not checked).
#include <vw/Camera/LinearPushbroomModel.h>
#include <vw/Camera/OrbitingPushbroomModel.h>

#include "CvProjectPoints.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace {
using namespace vw;
using namespace vw::camera;

constexpr int kPoints = 10000;

LinescanSensor sensor() {
  LinescanSensor s;
  s.lines = 4000;
  s.samples = 2000;
  s.line_period = 5e-3;
  s.focal_length = 5000;
  s.principal_sample = 999.5;
  return s;
}

// A circular Mars orbit (radius 3600 km) sampled every 4 s, a nadir pointing that slowly
// rolls, sampled every 2 s.
OrbitingPushbroomModel make_orbiter() {
  double const r = 3.6e6, w = std::sqrt(4.2828e13 / (r * r * r));
  Vector3 const e1(1, 0, 0), e2(0, std::cos(1.2), std::sin(1.2));
  auto pos = [&](double t) { return (e1 * std::cos(w * t) + e2 * std::sin(w * t)) * r; };
  std::vector<Vector3> positions;
  std::vector<Quat> poses;
  for (int k = 0; k < 36; ++k) positions.push_back(pos(-60 + 4.0 * k));
  for (int k = 0; k < 61; ++k) {
    double const t = -50 + 2.0 * k;
    Vector3 const z = normalize(-pos(t)), y = normalize(e1 * -std::sin(w * t) + e2 * std::cos(w * t));
    Vector3 const x = cross_prod(y, z);
    Quat const nadir(Matrix3x3(x(0), y(0), z(0), x(1), y(1), z(1), x(2), y(2), z(2)));
    poses.push_back(nadir * Quat::from_axis_angle(Vector3(0, 1, 0), 0.05 + 2e-3 * t));
  }
  return OrbitingPushbroomModel(sensor(), -60, 4, positions, -50, 2, poses);
}

struct Inputs {
  LinearPushbroomModel linear{sensor(), Vector3(0, 0, 2.1e5), Vector3(0, -3400, 0),
                              Quat(Matrix3x3(1, 0, 0, 0, -1, 0, 0, 0, -1))};
  OrbitingPushbroomModel orbit = make_orbiter();
  std::vector<Vector2> pixels;
  std::vector<Vector3> linear_points, orbit_points;
  std::vector<cv::Point3d> cv_points;
  std::vector<cv::Point2d> cv_pixels;
  cv::Matx33d K{5000, 0, 999.5, 0, 5000, 1999.5, 0, 0, 1};
  cv::Vec3d rvec{0, 0, 0}, tvec{0, 0, 0};

  Inputs() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1999), v(0, 3999), range(1.9e5, 2.3e5);
    for (int i = 0; i < kPoints; ++i) {
      Vector2 const p(u(rng), v(rng));
      double const d = range(rng);
      pixels.push_back(p);
      linear_points.push_back(linear.camera_center(p) + linear.pixel_to_vector(p) * d);
      orbit_points.push_back(orbit.camera_center(p) + orbit.pixel_to_vector(p) * d);
      // The pinhole's points: the same spread of the image at the same depth.
      cv_points.emplace_back((p(0) - 999.5) * d / 5000, (p(1) - 1999.5) * d / 5000, d);
    }
  }
};
Inputs& inputs() {
  static Inputs in;
  return in;
}

constexpr char kCheck[] = "point_to_pixel vs projectPoints (px)";

template <class Model> void p2p(benchmark::State& state, Model const& cam, std::vector<Vector3> const& pts) {
  if (!vw::bench::agrees(state, kCheck)) return;
  for (auto _ : state)
    for (Vector3 const& p : pts) benchmark::DoNotOptimize(cam.point_to_pixel(p));
  state.SetItemsProcessed(state.iterations() * int64_t(pts.size()));
}
template <class Model> void p2v(benchmark::State& state, Model const& cam) {
  for (auto _ : state)
    for (Vector2 const& p : inputs().pixels) benchmark::DoNotOptimize(cam.pixel_to_vector(p));
  state.SetItemsProcessed(state.iterations() * int64_t(inputs().pixels.size()));
}
void cv_project(benchmark::State& state) { vw::bench::cv_project_benchmark(state, inputs(), kCheck); }

} // namespace

int main(int argc, char** argv) {
  Inputs& in = inputs();
  // Through the CameraModel interface, as users call it.
  CameraModel const& lin = in.linear;
  CameraModel const& orb = in.orbit;
  using vw::bench::register_timed;
  auto const us = benchmark::kMicrosecond;
  register_timed("linear/point_to_pixel", [&](benchmark::State& s) { p2p(s, lin, in.linear_points); }, us);
  register_timed("linear/pixel_to_vector", [&](benchmark::State& s) { p2v(s, lin); }, us);
  register_timed("orbit/point_to_pixel", [&](benchmark::State& s) { p2p(s, orb, in.orbit_points); }, us);
  register_timed("orbit/pixel_to_vector", [&](benchmark::State& s) { p2v(s, orb); }, us);
  register_timed("cv/projectPoints", cv_project, us);
  auto prepare = [&] {  // the agreement check: all three image each point at the pixel it was built from
    vw::bench::cv_project_points(in);
    double worst = 0;
    for (int i = 0; i < kPoints; ++i) {
      Vector2 const cvp(in.cv_pixels[i].x, in.cv_pixels[i].y);
      worst = std::max({worst, norm_inf(lin.point_to_pixel(in.linear_points[i]) - cvp),
                        norm_inf(orb.point_to_pixel(in.orbit_points[i]) - cvp)});
    }
    vw::bench::record_agreement(kCheck, worst, 1e-6);
  };
  return vw::bench::run_main(argc, argv, prepare, [](vw::bench::RatioReporter const& rep) {
    if (rep.time("cv/projectPoints") == 0) return;
    std::printf("\n%-24s %14s %14s %9s %9s\n", "per 10000 points", "points/s", "fastest pts/s",
                "median", "fastest");
    std::printf("%-24s %14s %14s %9s %9s\n", "", "", "", "/ cv", "/ cv");
    for (char const* name : {"linear/point_to_pixel", "linear/pixel_to_vector", "orbit/point_to_pixel",
                             "orbit/pixel_to_vector", "cv/projectPoints"})
      if (auto const r = rep.ratio(name, "cv/projectPoints"); r.ok())  // microseconds
        std::printf("%-24s %14.4g %14.4g %9.2f %9.2f\n", name, kPoints / (r.num * 1e-6),
                    kPoints / (rep.min_time(name) * 1e-6), r.median, r.fastest);
  });
}
