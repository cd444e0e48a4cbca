// inverse_bayer_filter next to OpenCV's demosaicing (cv::cvtColor with COLOR_Bayer..2BGR,
// which is bilinear, and the _EA edge-aware variant) on real photographs.
//
// OpenCV names a pattern by the second row's second and third pixels, so our RGGB (R G / G B:
// row 2 reads G B G B, its 2nd and 3rd pixels are B and G) is its "BG"; the mapping is
// checked below on flat colours, where only the right one gives the colour back.
#include <vw/Camera/BayerFilter.h>

#include "CameraTestSupport.h"
#include "BayerTestUtils.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>

using namespace vw;
using namespace vw::camera;
using namespace vw::camera::test;

namespace {

struct Mapping {
  BayerPattern ours;
  int bilinear, ea;
};
constexpr Mapping kMappings[] = {
    {BayerPattern::RGGB, cv::COLOR_BayerBG2BGR, cv::COLOR_BayerBG2BGR_EA},
    {BayerPattern::BGGR, cv::COLOR_BayerRG2BGR, cv::COLOR_BayerRG2BGR_EA},
    {BayerPattern::GRBG, cv::COLOR_BayerGB2BGR, cv::COLOR_BayerGB2BGR_EA},
    {BayerPattern::GBRG, cv::COLOR_BayerGR2BGR, cv::COLOR_BayerGR2BGR_EA},
};

cv::Mat to_mat(ImageView<uint8_t> const& m) {
  cv::Mat out(m.rows(), m.cols(), CV_8UC1);
  for (int32 y = 0; y < m.rows(); ++y) std::memcpy(out.ptr<uint8_t>(y), &m(0, y), std::size_t(m.cols()));
  return out;
}

/// A BGR cv::Mat as an RGB image.
ImageView<PixelRGB<uint8_t>> from_bgr(cv::Mat const& bgr) {
  ImageView<PixelRGB<uint8_t>> out(bgr.cols, bgr.rows);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      cv::Vec3b const p = bgr.at<cv::Vec3b>(y, x);
      out(x, y) = PixelRGB<uint8_t>(p[2], p[1], p[0]);
    }
  return out;
}

} // namespace

TEST(BayerFilterOpenCV, PatternNamesMapAsDocumented) {
  ImageView<PixelRGB<uint8_t>> flat(16, 12);
  std::fill(flat.begin(), flat.end(), PixelRGB<uint8_t>(200, 90, 30));
  for (Mapping const& m : kMappings)
    for (Mapping const& other : kMappings) {
      ImageView<PixelRGB<uint8_t>> const back = from_bgr([&] {
        cv::Mat bgr;
        cv::cvtColor(to_mat(mosaic(flat, m.ours)), bgr, other.bilinear);
        return bgr;
      }());
      bool const exact = back(8, 6) == PixelRGB<uint8_t>(200, 90, 30);
      EXPECT_EQ(exact, &m == &other) << "pattern " << int(m.ours) << " with OpenCV code " << other.bilinear;
    }
}

// Also at least the PSNR the scalar kernels had on these crops (the lowest over the four
// patterns, rounded down to 0.01 dB).
TEST(BayerFilterOpenCV, BeatsOpenCVBilinearOnPhotographs) {
  std::map<std::string, double> const min_psnr = {{"fruits.jpg", 37.17}, {"baboon.jpg", 24.46}, {"building.jpg", 39.16}};
  if (!std::filesystem::exists(data_file("fruits.jpg"))) GTEST_SKIP() << "no " << data_file("fruits.jpg");
  for (char const* name : {"fruits.jpg", "baboon.jpg", "building.jpg", "lena.jpg"}) {
    if (!std::filesystem::exists(data_file(name))) continue;
    cv::Mat bgr = cv::imread(data_file(name), cv::IMREAD_COLOR);
    ASSERT_FALSE(bgr.empty()) << name;
    bgr = bgr(cv::Rect(0, 0, std::min(bgr.cols, 256), std::min(bgr.rows, 192))).clone();
    ImageView<PixelRGB<uint8_t>> const rgb = from_bgr(bgr);
    for (Mapping const& m : kMappings) {
      ImageView<uint8_t> const raw = mosaic(rgb, m.ours);
      ImageView<PixelRGB<uint8_t>> ours = inverse_bayer_filter(raw, m.ours);
      cv::Mat out;
      cv::cvtColor(to_mat(raw), out, m.bilinear);
      ImageView<PixelRGB<uint8_t>> const cv_bilinear = from_bgr(out);
      cv::cvtColor(to_mat(raw), out, m.ea);
      ImageView<PixelRGB<uint8_t>> const cv_ea = from_bgr(out);
      constexpr int32 border = 4;  // OpenCV's borders differ from our reflection
      double const p_ours = psnr(rgb, ours, border), p_bil = psnr(rgb, cv_bilinear, border);
      ImageView<PixelRGB<uint8_t>> const ref = bilinear_demosaic(raw, m.ours);
      std::printf("%-12s pattern %d  PSNR ours %.2f  OpenCV bilinear %.2f  EA %.2f  (our bilinear %.2f)\n",
                  name, int(m.ours), p_ours, p_bil, psnr(rgb, cv_ea, border),
                  psnr(rgb, ref, border));
      EXPECT_GE(p_ours, p_bil + 1.5) << name;
      if (auto it = min_psnr.find(name); it != min_psnr.end()) {
        EXPECT_GE(p_ours, it->second) << name;
      }
      EXPECT_GE(p_ours, psnr(rgb, cv_ea, border) + 1.5) << name << " pattern " << int(m.ours);
      // The tests' own bilinear reference is OpenCV's, up to rounding.
      int worst = 0;
      for (int32 y = border; y < rgb.rows() - border; ++y)
        for (int32 x = border; x < rgb.cols() - border; ++x)
          for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(ref(x, y)[c]) - int(cv_bilinear(x, y)[c])));
      EXPECT_LE(worst, 1) << name;
    }
  }
}
