// Every stereo algorithm on opencv-doc's Aloe pair against its ground truth, next to OpenCV's
// StereoBM and StereoSGBM (MODE_SGBM_3WAY), the peers, on the same pair and range
// (dx in [-223, 0]), in one table: bad > 2 px, density and time. The sanitizer builds, some
// 30 times slower, score a band of 240 rows across the pair's middle instead; the goals are
// the same. Times are printed, never asserted (bench/Stereo times them properly).
#include <vw/Image/Algorithms.h>
#include <vw/Image/Manipulation.h>
#include <vw/Stereo/CorrelatorView.h>
#include <vw/Stereo/OptimizedCorrelator.h>
#include <vw/Stereo/SemiGlobalMatcher.h>

#include "AloeSupport.h"
#include "PyramidTestSupport.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

using namespace vw;
using namespace vw::stereo;
using namespace vw::stereo::test;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

ImageView<float> gray(ImageView<PixelGray<float>> const& im) {
  ImageView<float> out(im.cols(), im.rows());
  for (int y = 0; y < im.rows(); ++y)
    for (int x = 0; x < im.cols(); ++x) out(x, y) = im(x, y).v();
  return out;
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kBand = true;
#else
constexpr bool kBand = false;
#endif

// The pair, or under the sanitizers its rows [430, 670).
AloePair scored_pair() {
  AloePair aloe = load_aloe();
  if (!kBand) return aloe;
  int const y0 = 430, h = 240, w = aloe.left.cols();
  aloe.left = copy(crop(aloe.left, 0, y0, w, h));
  aloe.right = copy(crop(aloe.right, 0, y0, w, h));
  aloe.truth = copy(crop(aloe.truth, 0, y0, w, h));
  return aloe;
}

cv::Mat to_cv8(ImageView<float> const& im) {
  cv::Mat m(im.rows(), im.cols(), CV_8U);
  for (int y = 0; y < im.rows(); ++y)
    for (int x = 0; x < im.cols(); ++x) m.at<uint8>(y, x) = uint8(std::lround(std::clamp(im(x, y), 0.0f, 1.0f) * 255));
  return m;
}

using Disparity = ImageView<PixelMask<Vector2f>>;
BBox2i const kSearch(-(kAloeRange - 1), 0, kAloeRange - 1, 0);

struct Row {
  std::string name;
  DisparityScore score;
  double ms;
};

Row timed(std::string name, ImageView<uint8> const& truth, std::function<Disparity()> const& run) {
  auto const t0 = std::chrono::steady_clock::now();
  Disparity const d = run();
  double const ms = 1e3 * seconds_since(t0);
  return Row{std::move(name), score_against_truth(d, truth, kAloeRange), ms};
}

Row timed_peer(std::string name, ImageView<uint8> const& truth, cv::Ptr<cv::StereoMatcher> const& matcher,
               cv::Mat const& left, cv::Mat const& right) {
  cv::Mat disp16;
  auto const t0 = std::chrono::steady_clock::now();
  matcher->compute(left, right, disp16);
  double const ms = 1e3 * seconds_since(t0);
  ImageView<float> peer(disp16.cols, disp16.rows);
  for (int y = 0; y < disp16.rows; ++y)
    for (int x = 0; x < disp16.cols; ++x) peer(x, y) = disp16.at<int16_t>(y, x) / 16.0f;
  return Row{std::move(name), score_peer_against_truth(peer, truth, kAloeRange), ms};
}

}  // namespace

TEST(AloeOpenCV, EveryAlgorithmNextToStereoBMAndStereoSGBM) {
  if (!aloe_available()) GTEST_SKIP() << "opencv-doc's Aloe pair is not in the test data";
  AloePair const aloe = scored_pair();
  ImageView<float> const left = gray(aloe.left), right = gray(aloe.right);
  int const cols = left.cols(), rows = left.rows();
  cv::setNumThreads(2);
  cv::Mat const cv_left = to_cv8(left), cv_right = to_cv8(right);

  // The peers with the usual settings for a 224-disparity pair (OpenCV's stereo_match sample).
  Row const bm = timed_peer("StereoBM (block 9)", aloe.truth, cv::StereoBM::create(kAloeRange, 9), cv_left, cv_right);
  int const b = 5;
  Row const sgbm = timed_peer("StereoSGBM 3-way (block 5)", aloe.truth,
                              cv::StereoSGBM::create(0, kAloeRange, b, 8 * b * b, 32 * b * b, 1, 0, 10, 100, 1,
                                                     cv::StereoSGBM::MODE_SGBM_3WAY),
                              cv_left, cv_right);

  Row const block = timed("OptimizedCorrelator (census 3x3, 15x15)", aloe.truth, [&] {
    OptimizedCorrelator c(kSearch, 15, -1.0f, 1.05f, 1, CENSUS_CORRELATOR);
    c.set_threads(2);
    return c.correlate(left, right, nullptr, nullptr);
  });
  Row const pyramid = timed("CorrelatorView pyramid (LoG 1, 9x9 abs)", aloe.truth, [&] {
    CorrelatorView<PixelGray<float>, uint8, LogStereoPreprocessingFilter> view(
        aloe.left, aloe.right, all_valid(cols, rows), all_valid(cols, rows), LogStereoPreprocessingFilter(1.0));
    view.set_search_range(kSearch);
    view.set_kernel_size(Vector2i(9, 9));
    view.set_cross_corr_threshold(1);
    view.set_corr_score_threshold(1);
    return Disparity(view);
  });
  SemiGlobalOptions sgm_options;
  sgm_options.threads = 2;
  Row const sgm = timed("semi_global_matching", aloe.truth, [&] { return semi_global_matching(left, right, kSearch, sgm_options); });
  SemiGlobalOptions mgm_options = sgm_options;
  mgm_options.mgm = true;
  Row const mgm = timed("semi_global_matching, MGM", aloe.truth, [&] { return semi_global_matching(left, right, kSearch, mgm_options); });

  std::printf("Aloe%s, dx in [-223, 0], 2 threads:\n  %-42s %9s %8s %9s\n", kBand ? " (rows 430-669)" : "", "",
              "bad>2px", "density", "time");
  for (Row const* r : {&bm, &sgbm, &block, &pyramid, &sgm, &mgm})
    std::printf("  %-42s %8.2f%% %7.2f%% %7.0f ms\n", r->name.c_str(), 100 * r->score.bad, 100 * r->score.density, r->ms);

  // Block matching beats StereoBM on error and density.
  EXPECT_LT(block.score.bad, bm.score.bad);
  EXPECT_GT(block.score.density, bm.score.density);
  EXPECT_LT(pyramid.score.bad, 0.35);
  EXPECT_GT(pyramid.score.density, 0.5);
  // The semi-global matchers meet the goal (its StereoSGBM figures, 14.5 % at 73 %);
  // with the settings above the peer scores far better here, printed for comparison.
  for (Row const* r : {&sgm, &mgm}) {
    EXPECT_LT(r->score.bad, 0.145) << r->name;
    EXPECT_GE(r->score.density, 0.73) << r->name;
  }
}
