// Semi-global matching on opencv-doc's Aloe pair against its ground truth, next to OpenCV's
// StereoSGBM (MODE_SGBM_3WAY, the peer) on the same pair and range. The sanitizer
// builds, some 30 times slower, score a band of 240 rows across the pair's middle instead
// (the whole pair takes them half a minute); the goals are the same.
#include <vw/Image/Algorithms.h>
#include <vw/Image/Manipulation.h>
#include <vw/Stereo/SemiGlobalMatcher.h>

#include "AloeSupport.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <chrono>
#include <cstdio>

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
}  // namespace

TEST(SemiGlobalMatcherOpenCV, AloeMeetsTheGoalNextToStereoSGBM) {
  if (!aloe_available()) GTEST_SKIP() << "opencv-doc's Aloe pair is not in the test data";
  AloePair const aloe = scored_pair();
  ImageView<float> const left = gray(aloe.left), right = gray(aloe.right);
  BBox2i const search(-(kAloeRange - 1), 0, kAloeRange - 1, 0);

  SemiGlobalOptions options;
  options.threads = 2;
  auto t0 = std::chrono::steady_clock::now();
  ImageView<PixelMask<Vector2f>> const ours = semi_global_matching(left, right, search, options);
  double const our_time = seconds_since(t0);
  DisparityScore const s = score_against_truth(ours, aloe.truth, kAloeRange);

  // The peer with the usual settings for a 224-disparity pair (3-way, 5x5 blocks).
  cv::setNumThreads(2);
  int const block = 5;
  auto sgbm = cv::StereoSGBM::create(0, kAloeRange, block, 8 * block * block, 32 * block * block, 1, 0, 10, 100, 1,
                                     cv::StereoSGBM::MODE_SGBM_3WAY);
  cv::Mat disp16;
  t0 = std::chrono::steady_clock::now();
  sgbm->compute(to_cv8(left), to_cv8(right), disp16);
  double const cv_time = seconds_since(t0);
  ImageView<float> peer(disp16.cols, disp16.rows);
  for (int y = 0; y < disp16.rows; ++y)
    for (int x = 0; x < disp16.cols; ++x) peer(x, y) = disp16.at<int16_t>(y, x) / 16.0f;
  DisparityScore const p = score_peer_against_truth(peer, aloe.truth, kAloeRange);

  std::printf("Aloe%s, bad > 2 px / density / time (2 threads):\n  semi_global_matching %5.2f %% %5.2f %% %7.1f ms\n"
              "  StereoSGBM 3-way     %5.2f %% %5.2f %% %7.1f ms\n",
              kBand ? " (rows 430-669)" : "", 100 * s.bad, 100 * s.density, 1e3 * our_time, 100 * p.bad, 100 * p.density, 1e3 * cv_time);
  // The goal (its StereoSGBM figures, 14.5 % at 73 %); with these settings the peer
  // scores about 3.1 % at 88 % here, printed above for comparison.
  EXPECT_LT(s.bad, 0.145);
  EXPECT_GE(s.density, 0.73);
}

TEST(SemiGlobalMatcherOpenCV, AloeWithMgm) {
  if (!aloe_available()) GTEST_SKIP() << "opencv-doc's Aloe pair is not in the test data";
  AloePair const aloe = scored_pair();
  SemiGlobalOptions options;
  options.mgm = true;
  options.threads = 2;
  ImageView<PixelMask<Vector2f>> const d =
      semi_global_matching(gray(aloe.left), gray(aloe.right), BBox2i(-(kAloeRange - 1), 0, kAloeRange - 1, 0), options);
  DisparityScore const s = score_against_truth(d, aloe.truth, kAloeRange);
  std::printf("Aloe with MGM: bad > 2 px %.2f %%, density %.2f %%\n", 100 * s.bad, 100 * s.density);
  EXPECT_LT(s.bad, 0.145);
  EXPECT_GE(s.density, 0.73);
}
