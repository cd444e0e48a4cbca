// The guide's reference pipeline (chapter 11: ScaledInterestPointDetector with LoGInterest,
// SIFT_Descriptor from the recorded history) on graf1.png, next to OpenCV's SIFT
// detectAndCompute on the same image. The threshold is set so that both find about the
// same number of points (printed). These are the reference detectors, not the fast path.
#include <vw/Core/Settings.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/InterestPoint/Descriptor.h>
#include <vw/InterestPoint/Detector.h>

#include <BenchRatio.h>
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace {
using namespace vw;
using namespace vw::ip;

std::string const kImage = std::string(VW_TEST_DATA_DIR) + "/opencv/graf1.png";
constexpr float kThreshold = 0.03f;  // about as many points as OpenCV's SIFT finds

struct Inputs {
  ImageView<float> image;
  cv::Mat mat;
  Inputs() {
    read_image(image, kImage);
    // The same 8-bit gray values for OpenCV (read_image gave them scaled to 0..1).
    mat = cv::Mat(image.rows(), image.cols(), CV_8U);
    for (int32 y = 0; y < image.rows(); ++y)
      for (int32 x = 0; x < image.cols(); ++x) mat.at<unsigned char>(y, x) = (unsigned char)(image(x, y) * 255 + 0.5f);
  }
};
Inputs& inputs() {
  static Inputs in;
  return in;
}

void set_threads(int n) {
  vw_settings().set_default_num_threads(n);
  cv::setNumThreads(n);
}

std::size_t detect_and_describe(bool describe) {
  LoGInterest<float> log;
  InterestThreshold<float> threshold(kThreshold);
  ScaledInterestPointDetector<float> detector(&log, &threshold);
  ImageOctaveHistory<ImageInterestData<float>> history;
  if (describe) detector.record_history(&history);
  std::vector<InterestPoint> points = interest_points(inputs().image, &detector);
  if (describe) generate_descriptors(points, history, SIFT_Descriptor<float>());
  return points.size();
}

void vw_detect(benchmark::State& state, int threads) {
  set_threads(threads);
  std::size_t n = 0;
  for (auto _ : state) n = detect_and_describe(false);
  state.counters["points"] = double(n);
}
void vw_detect_describe(benchmark::State& state, int threads) {
  set_threads(threads);
  std::size_t n = 0;
  for (auto _ : state) n = detect_and_describe(true);
  state.counters["points"] = double(n);
}
void cv_sift(benchmark::State& state, int threads) {
  set_threads(threads);
  cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  std::vector<cv::KeyPoint> keys;
  cv::Mat desc;
  for (auto _ : state) {
    keys.clear();
    sift->detectAndCompute(inputs().mat, cv::noArray(), keys, desc);
  }
  state.counters["points"] = double(keys.size());
}

} // namespace

int main(int argc, char** argv) {
  for (int threads : {1, 2}) {
    vw::bench::register_threaded("detect/vw", threads, vw_detect);
    vw::bench::register_threaded("detect_describe/vw", threads, vw_detect_describe);
    vw::bench::register_threaded("sift/cv", threads, cv_sift);
  }
  return vw::bench::run_main(argc, argv, [] { inputs(); }, [](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-40s %9s %9s %8s %8s\n", "ratio = time(vw) / time(OpenCV SIFT)", "vw_ms", "cv_ms", "median",
                "fastest");
    for (char const* what : {"detect", "detect_describe"})
      for (int t : {1, 2}) {
        std::string const vw_name = std::string(what) + "/vw/" + std::to_string(t) + "t";
        std::string const cv_name = "sift/cv/" + std::to_string(t) + "t";
        if (auto const r = rep.ratio(vw_name, cv_name); r.ok())
          std::printf("%-40s %9.2f %9.2f %8.3f %8.3f\n", vw_name.c_str(), r.num, r.den, r.median, r.fastest);
      }
  });
}
