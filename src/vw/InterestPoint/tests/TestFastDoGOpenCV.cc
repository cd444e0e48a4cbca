// FastDoGDetector + GradientHistogramDescriptor against OpenCV's SIFT on opencv-doc's graf1.png
// -> graf3.png (40 degrees of viewpoint change) with the true homography H1to3p.xml. Both sets
// of points are matched the same way here: cv::BFMatcher (L2) 2-NN with the ratio test at 0.8
// on distances, then cv::findHomography with RANSAC at 3 px. Ours must give at least as many
// RANSAC inliers as SIFT and a smaller mean error of the fitted homography against the true
// one, |H p - H_true p| averaged over every 4th pixel of graf1. RANSAC's figures move by tens
// of inliers and by a pixel or more of mean error with small changes of the point set (its
// sampling stops at random), so the test also compares the ratio-test matches directly: how
// many lie within 3 px of the true homography, and how far from it on average.
#include <vw/InterestPoint/FastDoG.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {
using namespace vw;

std::filesystem::path data_dir() {
#ifdef VW_TEST_DATA_DIR
  return std::filesystem::path(VW_TEST_DATA_DIR) / "opencv";
#else
  return {};
#endif
}

ImageView<float> to_vw(cv::Mat const& gray8) {
  ImageView<float> im(gray8.cols, gray8.rows);
  for (int y = 0; y < gray8.rows; ++y)
    for (int x = 0; x < gray8.cols; ++x) im(x, y) = gray8.at<uchar>(y, x) / 255.f;
  return im;
}

struct Outcome {
  int matches = 0, inliers = 0;
  int correct = 0;          // ratio-test matches within 3 px of the true homography
  double correct_error = 0; // their mean distance from it
  double mean_error = 1e9;
};

double mean_error(cv::Mat const& H, cv::Mat const& Ht, cv::Size size) {
  double sum = 0;
  long n = 0;
  for (int y = 0; y < size.height; y += 4)
    for (int x = 0; x < size.width; x += 4) {
      auto map = [&](cv::Mat const& M, double& u, double& v) {
        double const w = M.at<double>(2, 0) * x + M.at<double>(2, 1) * y + M.at<double>(2, 2);
        u = (M.at<double>(0, 0) * x + M.at<double>(0, 1) * y + M.at<double>(0, 2)) / w;
        v = (M.at<double>(1, 0) * x + M.at<double>(1, 1) * y + M.at<double>(1, 2)) / w;
      };
      double u1, v1, u2, v2;
      map(H, u1, v1);
      map(Ht, u2, v2);
      sum += std::hypot(u1 - u2, v1 - v2);
      ++n;
    }
  return sum / double(n);
}

Outcome match_and_fit(std::vector<cv::Point2f> const& p1, cv::Mat const& d1, std::vector<cv::Point2f> const& p2,
                      cv::Mat const& d2, cv::Mat const& Ht, cv::Size size) {
  cv::BFMatcher bf(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  bf.knnMatch(d1, d2, knn, 2);
  std::vector<cv::Point2f> a, b;
  for (auto const& m : knn)
    if (m.size() == 2 && m[0].distance < 0.8f * m[1].distance) {
      a.push_back(p1[std::size_t(m[0].queryIdx)]);
      b.push_back(p2[std::size_t(m[0].trainIdx)]);
    }
  Outcome o;
  o.matches = int(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::vector<cv::Point2f> in{a[i]}, out;
    cv::perspectiveTransform(in, out, Ht);
    double const e = std::hypot(out[0].x - b[i].x, out[0].y - b[i].y);
    if (e < 3) ++o.correct, o.correct_error += e;
  }
  if (o.correct) o.correct_error /= o.correct;
  if (a.size() < 4) return o;
  cv::Mat mask;
  cv::Mat const H = cv::findHomography(a, b, cv::RANSAC, 3.0, mask);
  if (H.empty()) return o;
  o.inliers = cv::countNonZero(mask);
  o.mean_error = mean_error(H, Ht, size);
  return o;
}

void ours(cv::Mat const& gray, std::vector<cv::Point2f>& pts, cv::Mat& desc) {
  ip::FastDoGDetector det;
  std::vector<ip::InterestPoint> const ips = det.process_image(to_vw(gray));
  desc.create(int(ips.size()), 128, CV_32F);
  for (std::size_t i = 0; i < ips.size(); ++i) {
    pts.emplace_back(ips[i].x, ips[i].y);
    EXPECT_EQ(ips[i].descriptor.size(), 128u);
    for (int k = 0; k < 128; ++k) desc.at<float>(int(i), k) = ips[i].descriptor[std::size_t(k)];
  }
}

TEST(FastDoGOpenCV, BeatsSiftOnGraf1ToGraf3) {
  cv::Mat const g1 = cv::imread((data_dir() / "graf1.png").string(), cv::IMREAD_GRAYSCALE);
  cv::Mat const g3 = cv::imread((data_dir() / "graf3.png").string(), cv::IMREAD_GRAYSCALE);
  cv::FileStorage fs((data_dir() / "H1to3p.xml").string(), cv::FileStorage::READ);
  if (g1.empty() || g3.empty() || !fs.isOpened()) GTEST_SKIP() << "opencv-doc's graf images are not installed";
  cv::Mat Ht;
  fs.getFirstTopLevelNode() >> Ht;
  ASSERT_EQ(Ht.rows, 3);

  cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  std::vector<cv::KeyPoint> k1, k3;
  cv::Mat sd1, sd3;
  sift->detectAndCompute(g1, cv::noArray(), k1, sd1);
  sift->detectAndCompute(g3, cv::noArray(), k3, sd3);
  std::vector<cv::Point2f> sp1, sp3;
  cv::KeyPoint::convert(k1, sp1);
  cv::KeyPoint::convert(k3, sp3);
  Outcome const s = match_and_fit(sp1, sd1, sp3, sd3, Ht, g1.size());

  std::vector<cv::Point2f> op1, op3;
  cv::Mat od1, od3;
  ours(g1, op1, od1);
  ours(g3, op3, od3);
  Outcome const o = match_and_fit(op1, od1, op3, od3, Ht, g1.size());

  auto show = [](char const* who, std::size_t n1, std::size_t n3, Outcome const& r) {
    std::printf("%s: %zu / %zu points, %d matches (%d within 3 px of the truth, mean %.3f px), %d inliers, "
                "mean error %.3f px\n", who, n1, n3, r.matches, r.correct, r.correct_error, r.inliers, r.mean_error);
  };
  show("SIFT", sp1.size(), sp3.size(), s);
  show("ours", op1.size(), op3.size(), o);
  // The matches themselves, before RANSAC's sampling: more correct ones, better placed.
  EXPECT_GT(o.correct, s.correct);
  EXPECT_LT(o.correct_error, s.correct_error);
  EXPECT_GE(o.inliers, 413);
  EXPECT_GE(o.inliers, s.inliers);
  EXPECT_LT(o.mean_error, s.mean_error);
}

} // namespace
