// Transforms compared with OpenCV's cv::remap and cv::warpPerspective on real photographs
// (Debian's opencv-doc samples), as float32.
//
// The one convention that differs: OpenCV quantizes source positions to 1/32 pixel
// (INTER_BITS = 5) in remap (even with float maps) and warpPerspective, for bilinear and
// bicubic interpolation; transform() interpolates at the exact position. So the comparisons
// that must agree to 1e-4 use positions that are multiples of 1/32 (translations by k/32,
// scalings by 1/2 with such offsets, and general maps rounded to 1/32 on both sides); for a
// general homography the difference is printed (it is about |gradient| / 64, several grey
// levels on sharp edges) and only bounded loosely. Pixel centres are at integers in both
// libraries; BORDER_CONSTANT 0 is ZeroEdgeExtension and BORDER_REPLICATE is
// ConstantEdgeExtension, which agree tap by tap, so the whole images are compared.
#include <vw/Image/ImageView.h>
#include <vw/Image/Transform.h>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

namespace {
using namespace vw;

std::string data_file(std::string const& name) {
#ifdef VW_TEST_DATA_DIR
  return std::string(VW_TEST_DATA_DIR) + "/opencv/" + name;
#else
  return name;
#endif
}

/// The photograph as float32 grey, or an empty Mat when it is not there.
cv::Mat load_grey(std::string const& name) {
  std::string const path = data_file(name);
  if (!std::filesystem::exists(path)) return cv::Mat();
  cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE), f;
  m.convertTo(f, CV_32F);
  return f;
}

ImageView<float> to_vw(cv::Mat const& m) {
  ImageView<float> im(m.cols, m.rows);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) im(x, y) = m.at<float>(y, x);
  return im;
}

/// Max |a - b| over the pixels at least `margin` from the edges.
double max_diff(ImageView<float> const& a, cv::Mat const& b, int margin = 0) {
  EXPECT_EQ(a.cols(), b.cols);
  EXPECT_EQ(a.rows(), b.rows);
  double m = 0;
  for (int y = margin; y < b.rows - margin; ++y)
    for (int x = margin; x < b.cols - margin; ++x) m = std::max(m, double(std::abs(a(x, y) - b.at<float>(y, x))));
  return m;
}

#define LOAD_OR_SKIP(var, name)                                             \
  cv::Mat var = load_grey(name);                                            \
  if (var.empty()) GTEST_SKIP() << "test image " << data_file(name) << " not found"

TEST(TransformOpenCV, TranslateByThirtySecondsMatchesRemap) {
  LOAD_OR_SKIP(src, "baboon.jpg");
  ImageView<float> im = to_vw(src);
  double const dx = 5 + 13 / 32.0, dy = -3 - 9 / 32.0;
  cv::Mat mx(src.rows, src.cols, CV_32F), my(src.rows, src.cols, CV_32F);
  for (int y = 0; y < src.rows; ++y)
    for (int x = 0; x < src.cols; ++x) {
      mx.at<float>(y, x) = float(x - dx);
      my.at<float>(y, x) = float(y - dy);
    }
  cv::Mat lin0, lin_rep, cub0, cub_rep;
  cv::remap(src, lin0, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::remap(src, lin_rep, mx, my, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::remap(src, cub0, mx, my, cv::INTER_CUBIC, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::remap(src, cub_rep, mx, my, cv::INTER_CUBIC, cv::BORDER_REPLICATE);
  EXPECT_LE(max_diff(translate(im, dx, dy), lin0), 1e-4);
  EXPECT_LE(max_diff(translate(im, dx, dy, ConstantEdgeExtension()), lin_rep), 1e-4);
  EXPECT_LE(max_diff(translate(im, dx, dy, ZeroEdgeExtension(), BicubicInterpolation()), cub0), 1e-4);
  EXPECT_LE(max_diff(translate(im, dx, dy, ConstantEdgeExtension(), BicubicInterpolation()), cub_rep), 1e-4);
}

TEST(TransformOpenCV, HalfScaleHomographyMatchesWarpPerspective) {
  LOAD_OR_SKIP(src, "building.jpg");
  ImageView<float> im = to_vw(src);
  // Reverse map (WARP_INVERSE_MAP): source = M * destination, positions on the 1/32 grid.
  cv::Matx33d const M(0.5, 0, 30.25, 0, 0.5, 17.59375, 0, 0, 1);
  Matrix3x3 const H = inverse(Matrix3x3(0.5, 0, 30.25, 0, 0.5, 17.59375, 0, 0, 1));  // forward
  for (int interp : {cv::INTER_LINEAR, cv::INTER_CUBIC})
    for (int border : {cv::BORDER_CONSTANT, cv::BORDER_REPLICATE}) {
      cv::Mat ref;
      cv::warpPerspective(src, ref, M, src.size(), interp | cv::WARP_INVERSE_MAP, border, cv::Scalar(0));
      ImageView<float> out;
      if (interp == cv::INTER_LINEAR && border == cv::BORDER_CONSTANT)
        out = transform(im, HomographyTransform(H), ZeroEdgeExtension(), BilinearInterpolation());
      if (interp == cv::INTER_LINEAR && border == cv::BORDER_REPLICATE)
        out = transform(im, HomographyTransform(H), ConstantEdgeExtension(), BilinearInterpolation());
      if (interp == cv::INTER_CUBIC && border == cv::BORDER_CONSTANT)
        out = transform(im, HomographyTransform(H), ZeroEdgeExtension(), BicubicInterpolation());
      if (interp == cv::INTER_CUBIC && border == cv::BORDER_REPLICATE)
        out = transform(im, HomographyTransform(H), ConstantEdgeExtension(), BicubicInterpolation());
      EXPECT_LE(max_diff(out, ref), 1e-4) << "interp " << interp << " border " << border;
    }
}

TEST(TransformOpenCV, GeneralHomographyOnRoundedPositionsMatchesAndDiffersOtherwise) {
  LOAD_OR_SKIP(src, "baboon.jpg");
  ImageView<float> im = to_vw(src);
  cv::Matx33d const M(0.93, 0.12, 14.3, -0.08, 1.02, 9.7, 0.00021, -0.00013, 1.0);  // reverse map
  Matrix3x3 const Mv(0.93, 0.12, 14.3, -0.08, 1.02, 9.7, 0.00021, -0.00013, 1.0);
  HomographyTransform const H(inverse(Mv));
  // The positions OpenCV samples: the reverse map rounded to 1/32, as a lookup table.
  ImageView<Vector2> table(src.cols, src.rows);
  for (int y = 0; y < src.rows; ++y)
    for (int x = 0; x < src.cols; ++x) {
      double const w = M(2, 0) * x + M(2, 1) * y + M(2, 2);
      double const sx = (M(0, 0) * x + M(0, 1) * y + M(0, 2)) / w, sy = (M(1, 0) * x + M(1, 1) * y + M(1, 2)) / w;
      table(x, y) = Vector2(std::round(sx * 32) / 32, std::round(sy * 32) / 32);
    }
  for (int interp : {cv::INTER_LINEAR, cv::INTER_CUBIC}) {
    cv::Mat ref;
    cv::warpPerspective(src, ref, M, src.size(), interp | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
    ImageView<float> exact, rounded;
    if (interp == cv::INTER_LINEAR) {
      exact = transform(im, H, ConstantEdgeExtension(), BilinearInterpolation());
      rounded = transform(im, PointLookupTransform(table), ConstantEdgeExtension(), BilinearInterpolation());
    } else {
      exact = transform(im, H, ConstantEdgeExtension(), BicubicInterpolation());
      rounded = transform(im, PointLookupTransform(table), ConstantEdgeExtension(), BicubicInterpolation());
    }
    double const d_rounded = max_diff(rounded, ref, 2), d_exact = max_diff(exact, ref, 2);
    std::cout << (interp == cv::INTER_LINEAR ? "bilinear" : "bicubic")
              << ": max |vw - warpPerspective| on 1/32-rounded positions " << d_rounded
              << ", at exact positions " << d_exact << " (grey levels 0..255)\n";
    // OpenCV accumulates the positions along a row in its own order, so where 32 * position
    // is within rounding of a half-integer (a handful of pixels) it rounds the other way.
    int ties = 0;
    for (int y = 2; y < src.rows - 2; ++y)
      for (int x = 2; x < src.cols - 2; ++x) {
        if (std::abs(rounded(x, y) - ref.at<float>(y, x)) <= 1e-4) continue;
        ++ties;
        double const w = M(2, 0) * x + M(2, 1) * y + M(2, 2);
        double const sx = (M(0, 0) * x + M(0, 1) * y + M(0, 2)) / w, sy = (M(1, 0) * x + M(1, 1) * y + M(1, 2)) / w;
        double const fx = sx * 32 - std::floor(sx * 32), fy = sy * 32 - std::floor(sy * 32);
        EXPECT_TRUE(std::abs(fx - 0.5) < 1e-6 || std::abs(fy - 0.5) < 1e-6) << x << "," << y << ": not a tie";
      }
    std::cout << "  pixels differing by more than 1e-4 on rounded positions (rounding ties): " << ties << " of "
              << (src.rows - 4) * (src.cols - 4) << "\n";
    EXPECT_LE(ties, 16);
    EXPECT_GT(d_exact, 1e-3);   // the quantization is visible ...
    EXPECT_LT(d_exact, 255.0 / 16);  // ... and bounded by |gradient| / 64
    // cv::remap with the same rounded maps agrees too.
    cv::Mat mx(src.rows, src.cols, CV_32F), my(src.rows, src.cols, CV_32F), ref2;
    for (int y = 0; y < src.rows; ++y)
      for (int x = 0; x < src.cols; ++x) {
        mx.at<float>(y, x) = float(table(x, y)[0]);
        my.at<float>(y, x) = float(table(x, y)[1]);
      }
    cv::remap(src, ref2, mx, my, interp, cv::BORDER_REPLICATE);
    EXPECT_LE(max_diff(rounded, ref2), 1e-4);
  }
}

TEST(TransformOpenCV, ColourImageTiledMatchesWarpPerspective) {
  std::string const path = data_file("fruits.jpg");
  cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) bgr = cv::imread(data_file("baboon.jpg"), cv::IMREAD_COLOR);
  if (bgr.empty()) GTEST_SKIP() << "no colour test image";
  cv::Mat f;
  bgr.convertTo(f, CV_32FC3);
  ImageView<PixelRGB<float>> im(f.cols, f.rows);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) {
      cv::Vec3f const v = f.at<cv::Vec3f>(y, x);
      im(x, y) = PixelRGB<float>(v[0], v[1], v[2]);
    }
  cv::Matx33d const M(0.5, 0.25, 20.5, -0.125, 0.5, 40.03125, 0, 0, 1);  // affine: on the 1/32 grid
  Matrix3x3 const Mv(0.5, 0.25, 20.5, -0.125, 0.5, 40.03125, 0, 0, 1);
  cv::Mat ref;
  cv::warpPerspective(f, ref, M, f.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  ImageView<PixelRGB<float>> out(f.cols, f.rows);
  RasterizeOptions opt;
  opt.num_threads = 2;
  opt.tile_size = Vector2i(0, 7);
  rasterize(transform(im, HomographyTransform(inverse(Mv))), out, opt);
  double m = 0;
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x)
      for (int c = 0; c < 3; ++c) m = std::max(m, double(std::abs(out(x, y)[c] - ref.at<cv::Vec3f>(y, x)[c])));
  EXPECT_LE(m, 1e-4);
}

} // namespace
