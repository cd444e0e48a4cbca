// Throughput of the CAHV family's projections, in points per second, on 2^16 points seen by
// a 1024x1024 navcam-like camera (45 degree field):
//   cahv/point_to_pixel, cahv/pixel_to_vector            CAHVModel, called on the concrete type
//   cahv/point_to_pixel_virtual                          the same through CameraModel const&
//   cahvor/point_to_pixel, cahvor/pixel_to_vector        CAHVORModel, R = (0, -0.1, 0.02)
//   cahvore/point_to_pixel, cahvore/pixel_to_vector      CAHVOREModel, the same perspective
//                                                        lens with a moving entrance pupil
//                                                        E = (0.01, -0.005, 0.001)
//   cahvore_fisheye/point_to_pixel, .../pixel_to_vector  CAHVOREModel, fisheye (L = 0) with
//                                                        hs = 461 (90 degrees at the corners)
//   cv/projectPoints                                     OpenCV's distortion-free pinhole with
//                                                        the same pose and intrinsics
// OpenCV has no CAHV model: its pinhole projectPoints (same geometry as a CAHV) is the
// reference; the ratio table is time(vw) / time(OpenCV) of the medians and of the fastest
// repetitions (run with --benchmark_repetitions=5 for the steadier figures). Only the CAHV
// computes the same pixels as projectPoints: before timing, both project every point and must
// agree within 1e-9 px (the same double arithmetic, reordered: ~1e-12 px is rounding), or
// the CAHV and OpenCV benchmarks fail. The distorted models have no OpenCV counterpart; their
// ratios are costs relative to a frame camera.
#include <vw/Camera/CAHVModel.h>
#include <vw/Camera/CAHVORModel.h>
#include <vw/Camera/CAHVOREModel.h>

#include "CvProjectPoints.h"

#include <cstdio>
#include <random>
#include <vector>

namespace {
using namespace vw;
using namespace vw::camera;

constexpr int kPoints = 1 << 16;

struct Inputs {
  CAHVModel cahv;
  CAHVORModel cahvor;
  CAHVOREModel cahvore, fisheye;
  std::vector<Vector3> points;
  std::vector<Vector2> pixels;
  std::vector<cv::Point3d> cv_points;
  std::vector<cv::Point2d> cv_pixels;
  cv::Mat rvec, tvec, K;

  Inputs() {
    Quat const q = Quat::from_axis_angle(Vector3(-0.2, 0.9, 0.4), 1.1);
    cahv = CAHVModel(1.0, Vector2(1 / 1236.0, 1 / 1236.0), 511.5, 511.5, Vector3(2.5, -1, 1.2),
                     q.rotate(Vector3(0, 0, 1)), q.rotate(Vector3(1, 0, 0)), q.rotate(Vector3(0, 1, 0)));
    cahvor = CAHVORModel(cahv.C, cahv.A, cahv.H, cahv.V, q.rotate(normalize(Vector3(0.006, -0.004, 1))),
                         Vector3(0, -0.1, 0.02));
    cahvore = CAHVOREModel(cahvor.C, cahvor.A, cahvor.H, cahvor.V, cahvor.O, cahvor.R,
                           Vector3(0.01, -0.005, 0.001), CAHVOREModel::perspective);
    CAHVModel const wide(1.0, Vector2(1 / 461.0, 1 / 461.0), 511.5, 511.5, cahv.C, cahv.A,
                         cahv.hprime(), cahv.vprime());
    fisheye = CAHVOREModel(wide.C, wide.A, wide.H, wide.V, cahvor.O, Vector3(0, -0.02, 0.001),
                           Vector3(0.01, -0.005, 0.001), CAHVOREModel::fisheye);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> pix(0, 1023), range(1, 100);
    for (int i = 0; i < kPoints; ++i) {
      Vector2 const p(pix(rng), pix(rng));
      pixels.push_back(p);
      points.push_back(cahv.C + cahv.pixel_to_vector(p) * range(rng));
      cv_points.emplace_back(points.back()[0], points.back()[1], points.back()[2]);
    }
    cv_pixels.resize(kPoints);
    // World -> camera: the rows of the rotation are H', V', A; t = -R C.
    cv::Matx33d R;
    Vector3 const axes[3] = {cahv.hprime(), cahv.vprime(), normalize(cahv.A)};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = axes[r][c];
    cv::Rodrigues(R, rvec);
    cv::Vec3d const Cw(cahv.C[0], cahv.C[1], cahv.C[2]);
    tvec = cv::Mat(-(R * Cw));
    K = (cv::Mat_<double>(3, 3) << cahv.hs(), 0, cahv.hc(), 0, cahv.vs(), cahv.vc(), 0, 0, 1);
  }
};
Inputs& inputs() {
  static Inputs in;
  return in;
}

template <class Model> void forward(benchmark::State& state, Model const& model) {
  Inputs& in = inputs();
  for (auto _ : state) {
    double sum = 0;
    for (Vector3 const& p : in.points) {
      Vector2 const pix = model.point_to_pixel(p);
      sum += pix[0] + pix[1];
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}

template <class Model> void backward(benchmark::State& state, Model const& model) {
  Inputs& in = inputs();
  for (auto _ : state) {
    double sum = 0;
    for (Vector2 const& p : in.pixels) {
      Vector3 const d = model.pixel_to_vector(p);
      sum += d[0] + d[1] + d[2];
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}

constexpr char kCheck[] = "cahv/point_to_pixel vs cv::projectPoints (px)";

void cahv_forward(benchmark::State& s) {
  if (vw::bench::agrees(s, kCheck)) forward(s, inputs().cahv);
}
void cahv_backward(benchmark::State& s) { backward(s, inputs().cahv); }
void cahv_forward_virtual(benchmark::State& s) {
  if (!vw::bench::agrees(s, kCheck)) return;
  CameraModel const* base = &inputs().cahv;
  benchmark::DoNotOptimize(base);  // keeps the call virtual
  forward(s, *base);
}
void cahvor_forward(benchmark::State& s) { forward(s, inputs().cahvor); }
void cahvor_backward(benchmark::State& s) { backward(s, inputs().cahvor); }
void cahvore_forward(benchmark::State& s) { forward(s, inputs().cahvore); }
void cahvore_backward(benchmark::State& s) { backward(s, inputs().cahvore); }
void fisheye_forward(benchmark::State& s) { forward(s, inputs().fisheye); }
void fisheye_backward(benchmark::State& s) { backward(s, inputs().fisheye); }
void cv_project(benchmark::State& state) { vw::bench::cv_project_benchmark(state, inputs(), kCheck); }

} // namespace

int main(int argc, char** argv) {
  struct Entry { char const* name; void (*fn)(benchmark::State&); };
  Entry const entries[] = {{"cahv/point_to_pixel", cahv_forward},
                           {"cahv/point_to_pixel_virtual", cahv_forward_virtual},
                           {"cahv/pixel_to_vector", cahv_backward},
                           {"cahvor/point_to_pixel", cahvor_forward},
                           {"cahvor/pixel_to_vector", cahvor_backward},
                           {"cahvore/point_to_pixel", cahvore_forward},
                           {"cahvore/pixel_to_vector", cahvore_backward},
                           {"cahvore_fisheye/point_to_pixel", fisheye_forward},
                           {"cahvore_fisheye/pixel_to_vector", fisheye_backward},
                           {"cv/projectPoints", cv_project}};
  for (Entry const& e : entries) vw::bench::register_timed(e.name, e.fn, benchmark::kMicrosecond);
  auto prepare = [] {
    // The reference must image the points where the CAHV does, or the comparison is moot.
    Inputs& in = inputs();
    vw::bench::cv_project_points(in);
    double worst = 0;
    for (int i = 0; i < kPoints; ++i) {
      Vector2 const p = in.cahv.point_to_pixel(in.points[i]);
      worst = std::max(worst, std::hypot(p[0] - in.cv_pixels[i].x, p[1] - in.cv_pixels[i].y));
    }
    vw::bench::record_agreement(kCheck, worst, 1e-9);
  };
  return vw::bench::run_main(argc, argv, prepare, [&entries](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-30s %12s %9s %9s\n", "ratio = time(vw) / time(cv)", "Mpoints/s", "median",
                "fastest");
    for (Entry const& e : entries)
      if (auto const r = rep.ratio(e.name, "cv/projectPoints"); r.ok())
        std::printf("%-30s %12.1f %9.3f %9.3f\n", e.name, kPoints / r.num, r.median, r.fastest);
  });
}
