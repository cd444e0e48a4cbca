// PinholeModel with TsaiLensDistortion against OpenCV's camera model on a real calibration:
// opencv-doc's left_intrinsics.yml (640x480, 5 distortion coefficients, 13 board poses),
// read with cv::FileStorage.
//
// Conventions: OpenCV's pose (rvec, tvec) maps world to camera, X_cam = R X + t; the
// PinholeModel's rotation maps camera to world, so it is R^T, and its centre is -R^T t.
// Pixel centres are at integers in both.
#include <vw/Camera/PinholeModel.h>

#include <gtest/gtest.h>

#include "CameraTestSupport.h"
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace {
using namespace vw::camera::test;
using namespace vw;
using namespace vw::camera;


struct Calibration {
  cv::Mat camera_matrix, distortion, extrinsics;  // extrinsics: one row (rvec, tvec) per view
  int width = 0, height = 0;
};

bool load_calibration(Calibration& cal) {
  std::string const path = data_file("left_intrinsics.yml");
  if (!std::filesystem::exists(path)) return false;
  cv::FileStorage fs(path, cv::FileStorage::READ);
  fs["camera_matrix"] >> cal.camera_matrix;
  fs["distortion_coefficients"] >> cal.distortion;
  fs["extrinsic_parameters"] >> cal.extrinsics;
  fs["image_width"] >> cal.width;
  fs["image_height"] >> cal.height;
  return !cal.camera_matrix.empty() && cal.distortion.total() == 5;
}

#define LOAD_OR_SKIP(cal)                                                                 \
  Calibration cal;                                                                        \
  if (!load_calibration(cal))                                                             \
  GTEST_SKIP() << data_file("left_intrinsics.yml") << " not found (VW_TEST_DATA_DIR)"

TsaiLensDistortion tsai_of(cv::Mat const& d, int count) {
  Vector<double> k(count);
  for (int i = 0; i < count; ++i) k(i) = d.at<double>(i);
  return TsaiLensDistortion(k);
}

// The PinholeModel of view `view` (or at the origin looking down +z for view < 0).
PinholeModel model_of(Calibration const& cal, int view, int coefficients,
                      cv::Mat* rvec_out = nullptr, cv::Mat* tvec_out = nullptr) {
  cv::Mat rvec = cv::Mat::zeros(3, 1, CV_64F), tvec = cv::Mat::zeros(3, 1, CV_64F);
  if (view >= 0)
    for (int i = 0; i < 3; ++i) {
      rvec.at<double>(i) = cal.extrinsics.at<double>(view, i);
      tvec.at<double>(i) = cal.extrinsics.at<double>(view, 3 + i);
    }
  cv::Mat r_cv;
  cv::Rodrigues(rvec, r_cv);
  Matrix3x3 r;  // camera to world: R_cv^T
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = r_cv.at<double>(j, i);
  Vector3 const t(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  Vector3 const center = -(r * t);
  if (rvec_out) *rvec_out = rvec;
  if (tvec_out) *tvec_out = tvec;
  cv::Mat const& k = cal.camera_matrix;
  return PinholeModel(center, r, k.at<double>(0, 0), k.at<double>(1, 1), k.at<double>(0, 2),
                      k.at<double>(1, 2), Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(0, 0, 1),
                      tsai_of(cal.distortion, coefficients));
}

} // namespace

TEST(PinholeOpenCV, BoardCornersProjectLikeProjectPointsInEveryView) {
  LOAD_OR_SKIP(cal);
  // The 9 x 6 inner corners of the calibration board, 25 mm apart, in its own frame.
  std::vector<cv::Point3d> corners;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 9; ++i) corners.emplace_back(0.025 * i, 0.025 * j, 0);
  for (int coefficients : {4, 5}) {
    for (int view = 0; view < cal.extrinsics.rows; ++view) {
      SCOPED_TRACE("view " + std::to_string(view) + ", " + std::to_string(coefficients) +
                   " coefficients");
      cv::Mat rvec, tvec;
      PinholeModel const cam = model_of(cal, view, coefficients, &rvec, &tvec);
      std::vector<cv::Point2d> expected;
      cv::projectPoints(corners, rvec, tvec, cal.camera_matrix,
                        cal.distortion.rowRange(0, coefficients), expected);
      double worst = 0;
      for (std::size_t i = 0; i < corners.size(); ++i) {
        Vector2 const pix = cam.point_to_pixel(Vector3(corners[i].x, corners[i].y, corners[i].z));
        worst = std::max(worst, norm_2(pix - Vector2(expected[i].x, expected[i].y)));
      }
      EXPECT_LT(worst, 1e-9) << "pixels";
    }
  }
}

// Our back-projection of every pixel of a grid over the whole image, projected by OpenCV,
// lands on the pixel again: the inverse of OpenCV's distortion, to 1e-6 px.
TEST(PinholeOpenCV, RaysOfTheWholeImageReprojectThroughProjectPoints) {
  LOAD_OR_SKIP(cal);
  cv::Mat rvec, tvec;
  PinholeModel const cam = model_of(cal, 3, 5, &rvec, &tvec);
  std::vector<cv::Point3d> points;
  std::vector<Vector2> pixels;
  for (int v = 0; v < cal.height; v += 8)
    for (int u = 0; u < cal.width; u += 8)
      for (Vector2 const p : {Vector2(u, v), Vector2(cal.width - 1, v), Vector2(u, cal.height - 1)}) {
        Vector3 const x = cam.camera_center() + cam.pixel_to_vector(p) * 1.7;
        points.emplace_back(x(0), x(1), x(2));
        pixels.push_back(p);
      }
  std::vector<cv::Point2d> projected;
  cv::projectPoints(points, rvec, tvec, cal.camera_matrix, cal.distortion, projected);
  double worst = 0;
  for (std::size_t i = 0; i < pixels.size(); ++i)
    worst = std::max(worst, norm_2(Vector2(projected[i].x, projected[i].y) - pixels[i]));
  EXPECT_LT(worst, 1e-6) << "pixels";
  std::cout << "worst reprojection through cv::projectPoints over " << pixels.size()
            << " pixels: " << worst << " px\n";
}

// cv::undistortPoints (iterated to convergence) and our undistortion agree.
TEST(PinholeOpenCV, UndistortionAgreesWithUndistortPoints) {
  LOAD_OR_SKIP(cal);
  PinholeModel const cam = model_of(cal, -1, 5);
  std::vector<cv::Point2d> distorted;
  for (int v = 0; v < cal.height; v += 20)
    for (int u = 0; u < cal.width; u += 20) distorted.emplace_back(u, v);
  std::vector<cv::Point2d> normalized;
  cv::undistortPoints(distorted, normalized, cal.camera_matrix, cal.distortion, cv::noArray(),
                      cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-15));
  double worst = 0;
  for (std::size_t i = 0; i < distorted.size(); ++i) {
    Vector2 const ours = cam.pixel_to_normalized(cam.lens_distortion().undistorted_coordinates(
        cam, Vector2(distorted[i].x, distorted[i].y)));
    worst = std::max(worst, norm_2(ours - Vector2(normalized[i].x, normalized[i].y)) *
                                cal.camera_matrix.at<double>(0, 0));
  }
  EXPECT_LT(worst, 1e-6) << "pixels";
  std::cout << "largest difference from cv::undistortPoints: " << worst << " px\n";
}
