// Descriptor matching at graf1/graf3 scale, 1 and 2 threads: the 2-NN search with the ratio
// test (0.8, on distances) of <vw/InterestPoint/Matcher.h> next to OpenCV's:
//   match/vw_bf      InterestPointMatcherSimple (the brute-force SIMD kernel)
//   match/vw_kdtree  InterestPointMatcher (exact KD-tree, nanoflann)
//   match/cv_bf      cv::BFMatcher(NORM_L2).knnMatch(k = 2) and the same ratio test (the peer)
//   match/cv_flann   cv::FlannBasedMatcher (approximate: 4 random trees, 32 checks), for reference
// The descriptors are OpenCV SIFT's of graf1.png and graf3.png (opencv-doc, in testdata),
// or, when the images are missing, SIFT-like synthetic ones of the same counts. Before
// timing, each vw matcher's matches are compared with BFMatcher's: the pairs found by one
// and not the other are counted; at most 0.1 % of the matches may differ (OpenCV's float
// distances and our double ones can rank a ratio within 1e-6 of 0.8 differently).
// The table at the end gives time(vw) / time(cv_bf), median of the repetitions and fastest.
#include <vw/Core/Settings.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelTypes.h>
#include <vw/InterestPoint/Matcher.h>

#include "BenchRatio.h"

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace {
using namespace vw;
using namespace vw::ip;

constexpr double kThreshold = 0.8;

struct Inputs {
  std::vector<InterestPoint> ip1, ip2;
  cv::Mat d1, d2;
  std::string source;
};

std::vector<InterestPoint> to_points(std::vector<cv::KeyPoint> const& kp, cv::Mat const& d) {
  std::vector<InterestPoint> out;
  for (int i = 0; i < d.rows; ++i) {
    InterestPoint p(kp[i].pt.x, kp[i].pt.y, kp[i].size / 2);
    p.descriptor = Vector<float>(std::size_t(d.cols), d.ptr<float>(i));
    out.push_back(std::move(p));
  }
  return out;
}

/// SIFT of a graf image, or nothing when it cannot be read.
bool sift(std::string const& file, std::vector<InterestPoint>& points, cv::Mat& desc) {
  if (!std::filesystem::exists(file)) return false;
  ImageView<PixelGray<uint8>> image;
  read_image(image, file);
  cv::Mat const m(image.rows(), image.cols(), CV_8U, static_cast<void*>(image.data()));
  std::vector<cv::KeyPoint> kp;
  cv::SIFT::create()->detectAndCompute(m, cv::noArray(), kp, desc);
  points = to_points(kp, desc);
  return true;
}

/// SIFT-like: non-negative, unit length, clamped at 0.2 and renormalized; a third of the
/// second set are noisy copies of the first's.
void synthetic(Inputs& in) {
  std::mt19937 rng(11);
  std::gamma_distribution<float> g(0.3f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  auto make = [&](int n, cv::Mat& d, cv::Mat const* from) {
    d.create(n, 128, CV_32F);
    for (int i = 0; i < n; ++i) {
      float* r = d.ptr<float>(i);
      for (int k = 0; k < 128; ++k)
        r[k] = from && i % 3 == 0 && i / 3 < from->rows ? std::max(0.0f, from->ptr<float>(i / 3)[k] + noise(rng)) : g(rng);
      for (int pass = 0; pass < 2; ++pass) {
        double s = 0;
        for (int k = 0; k < 128; ++k) s += double(r[k]) * r[k];
        for (int k = 0; k < 128; ++k) r[k] = std::min(float(r[k] / std::sqrt(s)), pass ? 1.0f : 0.2f);
      }
    }
  };
  make(2700, in.d1, nullptr);
  make(3500, in.d2, &in.d1);
  std::vector<cv::KeyPoint> kp1(2700), kp2(3500);
  in.ip1 = to_points(kp1, in.d1);
  in.ip2 = to_points(kp2, in.d2);
  in.source = "synthetic SIFT-like descriptors";
}

Inputs& inputs() {
  static Inputs in = [] {
    Inputs r;
    std::string const dir = std::string(VW_TEST_DATA_DIR) + "/opencv/";
    if (sift(dir + "graf1.png", r.ip1, r.d1) && sift(dir + "graf3.png", r.ip2, r.d2))
      r.source = "OpenCV SIFT of graf1.png and graf3.png";
    else
      synthetic(r);
    return r;
  }();
  return in;
}

void set_threads(int t) {
  vw_settings().set_default_num_threads(t);
  cv::setNumThreads(t);
}

MatchIndices cv_bf_match(Inputs const& in) {
  cv::BFMatcher bf(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  bf.knnMatch(in.d1, in.d2, knn, 2);
  MatchIndices out;
  for (auto const& m : knn)
    if (m.size() == 2 && m[0].distance < kThreshold * m[1].distance)
      out.emplace_back(std::size_t(m[0].queryIdx), std::size_t(m[0].trainIdx));
  return out;
}

MatchIndices cv_flann_match(Inputs const& in) {
  cv::FlannBasedMatcher flann;  // 4 randomized KD-trees, 32 checks
  std::vector<std::vector<cv::DMatch>> knn;
  flann.knnMatch(in.d1, in.d2, knn, 2);
  MatchIndices out;
  for (auto const& m : knn)
    if (m.size() == 2 && m[0].distance < kThreshold * m[1].distance)
      out.emplace_back(std::size_t(m[0].queryIdx), std::size_t(m[0].trainIdx));
  return out;
}

/// Pairs in one list and not the other.
std::size_t differing(MatchIndices const& a, MatchIndices const& b) {
  std::set<std::pair<std::size_t, std::size_t>> const sa(a.begin(), a.end()), sb(b.begin(), b.end());
  std::size_t n = 0;
  for (auto const& p : sa) n += !sb.count(p);
  for (auto const& p : sb) n += !sa.count(p);
  return n;
}

template <class Matcher> void vw_match(benchmark::State& s, int t) {
  set_threads(t);
  Inputs const& in = inputs();
  Matcher const matcher(kThreshold);
  std::vector<InterestPoint> m1, m2;
  for (auto _ : s) {
    matcher(in.ip1, in.ip2, m1, m2);
    benchmark::DoNotOptimize(m1.data());
  }
  s.counters["matches"] = double(m1.size());
}

void cv_bf(benchmark::State& s, int t) {
  set_threads(t);
  Inputs const& in = inputs();
  MatchIndices m;
  for (auto _ : s) benchmark::DoNotOptimize(m = cv_bf_match(in));
  s.counters["matches"] = double(m.size());
}

void cv_flann(benchmark::State& s, int t) {
  set_threads(t);
  Inputs const& in = inputs();
  MatchIndices m;
  for (auto _ : s) benchmark::DoNotOptimize(m = cv_flann_match(in));
  s.counters["matches"] = double(m.size());
}

void prepare() {
  Inputs const& in = inputs();
  std::printf("%s: %zu x %zu descriptors of %d values\n", in.source.c_str(), in.ip1.size(), in.ip2.size(), in.d1.cols);
  set_threads(2);
  MatchIndices const peer = cv_bf_match(in);
  double const tolerance = std::ceil(0.001 * double(peer.size()));
  auto const kd = InterestPointMatcher<>(kThreshold).match_indices(in.ip1, in.ip2);
  auto const bf = InterestPointMatcherSimple<>(kThreshold).match_indices(in.ip1, in.ip2);
  std::printf("matches: cv_bf %zu, vw_kdtree %zu, vw_bf %zu, cv_flann %zu\n", peer.size(), kd.size(), bf.size(),
              cv_flann_match(in).size());
  vw::bench::record_agreement("match/vw_kdtree: pairs differing from cv_bf", double(differing(kd, peer)), tolerance);
  vw::bench::record_agreement("match/vw_bf: pairs differing from cv_bf", double(differing(bf, peer)), tolerance);
  vw::bench::record_agreement("match/vw_bf: pairs differing from vw_kdtree", double(differing(bf, kd)), 0);
}

} // namespace

int main(int argc, char** argv) {
  for (int t : {1, 2}) {
    using vw::bench::checked;
    vw::bench::register_threaded("match/vw_bf", t,
                                 checked("match/vw_bf: pairs differing from cv_bf", vw_match<InterestPointMatcherSimple<>>));
    vw::bench::register_threaded("match/vw_kdtree", t,
                                 checked("match/vw_kdtree: pairs differing from cv_bf", vw_match<InterestPointMatcher<>>));
    vw::bench::register_threaded("match/cv_bf", t, cv_bf);
    vw::bench::register_threaded("match/cv_flann", t, cv_flann);
  }
  return vw::bench::run_main(argc, argv, prepare, [](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-40s %9s %9s %8s %8s   %s\n", "ratio = time(vw) / time(cv_bf)", "vw_ms", "cv_ms", "median",
                "fastest", "goal");
    for (char const* what : {"vw_bf", "vw_kdtree", "cv_flann"})
      for (int t : {1, 2}) {
        std::string const name = vw::bench::threads_name((std::string("match/") + what).c_str(), t);
        std::string const peer = vw::bench::threads_name("match/cv_bf", t);
        if (auto const r = rep.ratio(name, peer); r.ok())
          std::printf("%-40s %9.2f %9.2f %8.3f %8.3f   %s\n", name.c_str(), r.num, r.den, r.median, r.fastest,
                      std::string(what) == "cv_flann" ? "(reference)" : "<= 1.0");
      }
  });
}
