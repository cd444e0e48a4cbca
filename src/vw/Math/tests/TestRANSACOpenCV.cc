// RANSAC.h next to OpenCV's cv::findHomography (RANSAC, same threshold and confidence) on
// matches with 40 % outliers: both must recover the known homography; ours must find the
// true inlier set and fit its inliers at least as well as OpenCV's refinement does.
#include <vw/Math/Geometry.h>
#include <vw/Math/RANSAC.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <gtest/gtest.h>

#include <vector>

#include "FitTestData.h"

using namespace vw;

namespace {
double forward_cost(Matrix<double> const& H, vw::test::Matches const& m, std::vector<int> const& idx) {
  double c = 0;
  for (int i : idx) {
    double const e = math::InterestPointErrorMetric()(H, m.p1[i], m.p2[i]);
    c += e * e;
  }
  return c;
}
} // namespace

TEST(RANSACOpenCV, HomographyAgainstFindHomography) {
  Matrix3x3 const truth = vw::test::known_homography();
  for (unsigned seed : {21u, 22u, 23u}) {
    vw::test::Matches const m = vw::test::matches(truth, 700, 0.4, 0.5, seed);
    math::RandomSampleConsensus<math::HomographyFittingFunctor, math::InterestPointErrorMetric> ransac(
        math::HomographyFittingFunctor(), math::InterestPointErrorMetric(), 3.0);
    math::RANSACResult const ours = ransac.run(m.p1, m.p2);

    std::vector<cv::Point2d> a, b;
    for (std::size_t i = 0; i < m.p1.size(); ++i) {
      a.emplace_back(m.p1[i](0), m.p1[i](1));
      b.emplace_back(m.p2[i](0), m.p2[i](1));
    }
    cv::Mat mask;
    cv::Mat const h = cv::findHomography(a, b, cv::RANSAC, 3.0, mask, 2000, ransac.confidence());
    ASSERT_FALSE(h.empty());
    Matrix3x3 theirs;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) theirs(i, j) = h.at<double>(i, j);

    EXPECT_EQ(ours.inliers, m.truth) << seed;
    EXPECT_LT(vw::test::max_map_difference(Matrix3x3(ours.H), truth), 0.5) << seed;
    EXPECT_LT(vw::test::max_map_difference(theirs, truth), 0.5) << seed;
    EXPECT_LT(vw::test::max_map_difference(Matrix3x3(ours.H), theirs), 0.1) << seed;
    int agree = 0;
    for (int i : m.truth) agree += mask.at<uchar>(i) != 0;
    EXPECT_EQ(agree, int(m.truth.size())) << seed;
    EXPECT_LE(forward_cost(ours.H, m, m.truth), forward_cost(Matrix<double>(theirs), m, m.truth) * (1 + 1e-9))
        << seed;
  }
}
