// Undistortion of a real photograph compared with cv::undistort: opencv-doc's chessboard
// photo left01.jpg (640x480, grey) with its calibration left_intrinsics.yml, undistorted by
// camera_transform(image, distorted_pinhole, ideal_pinhole, ZeroEdgeExtension(),
// BilinearInterpolation()) with the ideal pinhole using the same camera matrix (OpenCV's
// newCameraMatrix = cameraMatrix), in float32 on both sides.
//
// Interpolation: cv::undistort rounds each source position to 1/32 pixel (its fixed-point
// maps) before its bilinear interpolation; camera_transform interpolates at the exact
// position. So the comparison with matched interpolation rounds our source positions to
// 1/32 pixel the same way (round to nearest) and must agree to 0.5 grey level; the
// comparison of our exact result is printed (it differs by up to |gradient| / 64 at the
// board's sharp edges). The geometry itself (the source position of every pixel) is compared
// with cv::initUndistortRectifyMap's float maps. Borders: 10 pixels are left out.
#include <vw/Camera/CameraTransform.h>
#include <vw/Camera/PinholeModel.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Transform.h>

#include <gtest/gtest.h>

#include "CameraTestSupport.h"
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

namespace {
using namespace vw::camera::test;
using namespace vw;
using namespace vw::camera;

constexpr int kMargin = 10;


struct Undistortion {
  cv::Mat K, D, grey8, grey;  // grey: float32
  ImageView<float> image;
  PinholeModel distorted, ideal;
};

bool load(Undistortion& s) {
  std::string const calib = data_file("left_intrinsics.yml"), photo = data_file("left01.jpg");
  if (!std::filesystem::exists(calib) || !std::filesystem::exists(photo)) return false;
  cv::FileStorage fs(calib, cv::FileStorage::READ);
  fs["camera_matrix"] >> s.K;
  fs["distortion_coefficients"] >> s.D;
  s.grey8 = cv::imread(photo, cv::IMREAD_GRAYSCALE);
  if (s.K.empty() || s.D.total() != 5 || s.grey8.empty()) return false;
  s.grey8.convertTo(s.grey, CV_32F);
  s.image = ImageView<float>(s.grey.cols, s.grey.rows);
  for (int y = 0; y < s.grey.rows; ++y)
    for (int x = 0; x < s.grey.cols; ++x) s.image(x, y) = s.grey.at<float>(y, x);
  Vector<double> k(5);
  for (int i = 0; i < 5; ++i) k(i) = s.D.at<double>(i);
  Matrix3x3 identity;
  identity.set_identity();
  double const fu = s.K.at<double>(0, 0), fv = s.K.at<double>(1, 1), cu = s.K.at<double>(0, 2),
               cv_ = s.K.at<double>(1, 2);
  s.distorted = PinholeModel(Vector3(), identity, fu, fv, cu, cv_, Vector3(1, 0, 0),
                             Vector3(0, 1, 0), Vector3(0, 0, 1), TsaiLensDistortion(k));
  s.ideal = PinholeModel(Vector3(), identity, fu, fv, cu, cv_);
  return true;
}

#define LOAD_OR_SKIP(s)                                                                      \
  Undistortion s;                                                                                   \
  if (!load(s))                                                                              \
  GTEST_SKIP() << "left01.jpg / left_intrinsics.yml not found in " << data_file("")

/// A transform whose source positions are rounded to 1/32 pixel, as OpenCV's remap does.
template <class T> struct ThirtySecondPixel : TransformBase<ThirtySecondPixel<T>> {
  T inner;
  explicit ThirtySecondPixel(T t) : inner(std::move(t)) {}
  Vector2 reverse(Vector2 const& p) const {
    Vector2 const s = inner.reverse(p);
    return Vector2(std::nearbyint(s(0) * 32) / 32, std::nearbyint(s(1) * 32) / 32);
  }
};

struct Difference {
  double max = 0, mean = 0;
};
template <class Pixel> Difference difference(ImageView<float> const& a, cv::Mat const& b) {
  Difference d;
  int n = 0;
  for (int y = kMargin; y < b.rows - kMargin; ++y)
    for (int x = kMargin; x < b.cols - kMargin; ++x) {
      double const e = std::abs(double(a(x, y)) - double(b.at<Pixel>(y, x)));
      d.max = std::max(d.max, e);
      d.mean += e;
      ++n;
    }
  d.mean /= n;
  return d;
}

} // namespace

TEST(UndistortOpenCV, SourcePositionsMatchInitUndistortRectifyMap) {
  LOAD_OR_SKIP(s);
  cv::Mat mx, my;
  cv::initUndistortRectifyMap(s.K, s.D, cv::noArray(), s.K, s.grey.size(), CV_32FC1, mx, my);
  CameraTransform<PinholeModel, PinholeModel> const ctx(s.distorted, s.ideal);
  double worst = 0, largest_shift = 0;
  for (int y = 0; y < s.grey.rows; ++y)
    for (int x = 0; x < s.grey.cols; ++x) {
      Vector2 const src = ctx.reverse(Vector2(x, y));
      worst = std::max(worst, norm_2(src - Vector2(mx.at<float>(y, x), my.at<float>(y, x))));
      largest_shift = std::max(largest_shift, norm_2(src - Vector2(x, y)));
    }
  EXPECT_LT(worst, 1e-3) << "pixels (OpenCV's maps are float32)";
  EXPECT_GT(largest_shift, 20.0) << "this lens distorts strongly";
  std::cout << "source positions vs cv::initUndistortRectifyMap: max " << worst
            << " px (largest distortion shift " << largest_shift << " px)\n";
}

TEST(UndistortOpenCV, ChessboardPhotoMatchesCvUndistort) {
  LOAD_OR_SKIP(s);
  cv::Mat reference;
  cv::undistort(s.grey, reference, s.K, s.D, s.K);

  // Matched interpolation: source positions rounded to 1/32 pixel on our side too.
  ImageView<float> const matched =
      transform(s.image, ThirtySecondPixel(CameraTransform<PinholeModel, PinholeModel>(s.distorted, s.ideal)),
                ZeroEdgeExtension(), BilinearInterpolation());
  Difference const dm = difference<float>(matched, reference);
  EXPECT_LE(dm.max, 0.5) << "grey levels";
  std::cout << "camera_transform (positions rounded to 1/32 px) vs cv::undistort, float32: max "
            << dm.max << ", mean " << dm.mean << " grey levels\n";

  // Our exact result, as camera_transform gives it.
  ImageView<float> const exact = camera_transform(s.image, s.distorted, s.ideal,
                                                  ZeroEdgeExtension(), BilinearInterpolation());
  Difference const de = difference<float>(exact, reference);
  EXPECT_LT(de.mean, 0.2);
  EXPECT_LT(de.max, 8.0);  // |gradient| / 64 at the sharpest edges
  std::cout << "camera_transform (exact positions) vs cv::undistort, float32: max " << de.max
            << ", mean " << de.mean << " grey levels\n";

  // And against OpenCV's 8-bit result (fixed-point weights, rounded output).
  cv::Mat reference8;
  cv::undistort(s.grey8, reference8, s.K, s.D, s.K);
  Difference const d8 = difference<unsigned char>(matched, reference8);
  EXPECT_LE(d8.max, 1.0);
  std::cout << "camera_transform (positions rounded to 1/32 px) vs cv::undistort, uint8: max "
            << d8.max << ", mean " << d8.mean << " grey levels\n";
}
