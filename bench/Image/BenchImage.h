// What the Image benchmark programs share besides BenchRatio.h: the peer's headers (OpenCV,
// when the build found it: VW_BENCH_HAVE_OPENCV) and one thread count set for both sides.
#ifndef VW_BENCH_IMAGE_BENCHIMAGE_H
#define VW_BENCH_IMAGE_BENCHIMAGE_H

#include <vw/Core/Settings.h>

#if VW_BENCH_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif
#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <string>

namespace vw::bench {

/// The thread count of vw's rasterizer (the default settings) and, with the peer, OpenCV's.
inline void set_threads(int n) {
  vw_settings().set_default_num_threads(n);
#if VW_BENCH_HAVE_OPENCV
  cv::setNumThreads(n);
#endif
}

/// The agreement check a benchmark's body waits for (see checked()): its group ("conv5" for
/// "conv5/vw") with the peer, none without it.
inline std::string peer_check(char const* name) {
#if VW_BENCH_HAVE_OPENCV
  return group_of(name);
#else
  (void)name;
  return {};
#endif
}

} // namespace vw::bench

#endif // VW_BENCH_IMAGE_BENCHIMAGE_H
