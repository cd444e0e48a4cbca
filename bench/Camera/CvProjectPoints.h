// The peer's side of the CAHV and linescan benchmarks: cv::projectPoints of an Inputs'
// cv_points through the pinhole (rvec, tvec, K) the models were built to agree with, into
// its cv_pixels.
#ifndef VW_BENCH_CAMERA_CVPROJECTPOINTS_H
#define VW_BENCH_CAMERA_CVPROJECTPOINTS_H

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <cstdint>

namespace vw::bench {

/// Projects in.cv_points into in.cv_pixels (the reference of the agreement check).
template <class Inputs> void cv_project_points(Inputs& in) {
  cv::projectPoints(in.cv_points, in.rvec, in.tvec, in.K, cv::noArray(), in.cv_pixels);
}

/// The benchmark of cv_project_points, run once the agreement check `check` has passed.
template <class Inputs> void cv_project_benchmark(benchmark::State& state, Inputs& in, char const* check) {
  if (!agrees(state, check)) return;
  for (auto _ : state) {
    cv_project_points(in);
    benchmark::DoNotOptimize(in.cv_pixels.data());
  }
  state.SetItemsProcessed(state.iterations() * int64_t(in.cv_points.size()));
}

} // namespace vw::bench

#endif // VW_BENCH_CAMERA_CVPROJECTPOINTS_H
