// <vw/Image/FFT.h> against OpenCV on real photographs (opencv-doc's baboon.jpg and
// fruits.jpg as float32 in [0, 1], cropped to keep the test quick under the sanitizers):
//   fft / ifft / rfft          cv::dft with DFT_COMPLEX_OUTPUT, cv::idft with DFT_SCALE, and
//                              the half spectrum (same sign and scaling conventions)
//   fft_convolution_filter     cv::filter2D with the kernel flipped and the anchor at
//                              (cols-1-ox, rows-1-oy) (filter2D correlates), for 15x15 and
//                              31x31 kernels, with matching borders: Constant =
//                              BORDER_REPLICATE, Zero = BORDER_CONSTANT (0), Reflect =
//                              BORDER_REFLECT_101, Symmetric = BORDER_REFLECT
// Spectra agree to 1e-5 of the largest coefficient, convolutions to 1e-4 absolute
// everywhere, borders included. (Periodic extension has no filter2D peer: it rejects
// BORDER_WRAP; TestFFT.cc checks it against a direct sum.)
#include <vw/Image/FFT.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelTypes.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

namespace {
using namespace vw;
using cf = std::complex<float>;

/// A gray float32 [0, 1] window of the photograph (odd-sized: FFTW and OpenCV both handle
/// non-power-of-two lengths), or an empty Mat when the test data is absent.
cv::Mat photo(std::string const& name, int cols, int rows) {
#ifdef VW_TEST_DATA_DIR
  std::filesystem::path const path = std::filesystem::path(VW_TEST_DATA_DIR) / "opencv" / name;
  cv::Mat gray = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (gray.empty()) return {};
  cv::Mat f;
  gray(cv::Rect(gray.cols / 4, gray.rows / 4, std::min(cols, gray.cols / 2), std::min(rows, gray.rows / 2)))
      .convertTo(f, CV_32F, 1.0 / 255);
  return f;
#else
  (void)name, (void)cols, (void)rows;
  return {};
#endif
}

#define VW_PHOTO_OR_SKIP(var, name, cols, rows)                                       \
  cv::Mat const var = photo(name, cols, rows);                                        \
  if (var.empty()) GTEST_SKIP() << "test image " << name << " not found (VW_TEST_DATA_DIR)"

template <class P> ImageView<P> to_vw(cv::Mat const& m) {
  ImageView<P> im(m.cols, m.rows);
  for (int y = 0; y < m.rows; ++y) std::memcpy(&im(0, y), m.ptr(y), sizeof(P) * m.cols);
  return im;
}

TEST(FFTOpenCV, SpectrumOfAPhotographMatchesCvDft) {
  VW_PHOTO_OR_SKIP(m, "baboon.jpg", 181, 143);
  ImageView<float> const im = to_vw<float>(m);
  cv::Mat spectrum;
  cv::dft(m, spectrum, cv::DFT_COMPLEX_OUTPUT);
  ImageView<cf> const ours = fft(im), peer = to_vw<cf>(spectrum);
  double const scale = std::abs(peer(0, 0));  // the DC term, the largest
  double worst = 0;
  for (int32 v = 0; v < im.rows(); ++v)
    for (int32 u = 0; u < im.cols(); ++u) worst = std::max(worst, double(std::abs(ours(u, v) - peer(u, v))));
  EXPECT_LT(worst, 1e-5 * scale);
  ImageView<cf> const half = rfft(im);
  for (int32 v = 0; v < im.rows(); ++v)
    for (int32 u = 0; u < half.cols(); ++u) ASSERT_LT(std::abs(half(u, v) - peer(u, v)), 1e-5 * scale);
  // the inverse, scaled as cv::idft with DFT_SCALE
  cv::Mat back;
  cv::idft(spectrum, back, cv::DFT_SCALE | cv::DFT_COMPLEX_OUTPUT);
  ImageView<cf> const ours_back = ifft(peer), peer_back = to_vw<cf>(back);
  worst = 0;
  for (int32 v = 0; v < im.rows(); ++v)
    for (int32 u = 0; u < im.cols(); ++u) worst = std::max(worst, double(std::abs(ours_back(u, v) - peer_back(u, v))));
  EXPECT_LT(worst, 1e-5);
}

template <class EdgeT> void expect_matches_filter2d(cv::Mat const& m, int k, int border, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> dist(-1.f, 1.f);
  ImageView<float> kernel(k, k);
  double sum = 0;
  for (float& v : kernel) sum += std::abs(v = dist(gen));
  for (float& v : kernel) v = float(v / sum);
  int const ox = k / 3, oy = k - 2;  // off-centre, to check the anchor arithmetic
  ImageView<float> const ours = fft_convolution_filter(to_vw<float>(m), kernel, ox, oy, EdgeT());
  cv::Mat flipped, out;
  cv::flip(cv::Mat(k, k, CV_32F, kernel.data()), flipped, -1);
  cv::filter2D(m, out, CV_32F, flipped, cv::Point(k - 1 - ox, k - 1 - oy), 0, border);
  ImageView<float> const peer = to_vw<float>(out);
  double worst = 0;
  for (int32 y = 0; y < peer.rows(); ++y)
    for (int32 x = 0; x < peer.cols(); ++x) worst = std::max(worst, double(std::abs(ours(x, y) - peer(x, y))));
  EXPECT_LT(worst, 1e-4) << "kernel " << k << " border " << border;
}

TEST(FFTOpenCV, ConvolutionOfPhotographsMatchesFilter2D) {
  VW_PHOTO_OR_SKIP(baboon, "baboon.jpg", 240, 180);
  VW_PHOTO_OR_SKIP(fruits, "fruits.jpg", 200, 160);
  unsigned seed = 1;
  for (cv::Mat const* m : {&baboon, &fruits})
    for (int k : {15, 31}) {
      expect_matches_filter2d<ConstantEdgeExtension>(*m, k, cv::BORDER_REPLICATE, seed++);
      expect_matches_filter2d<ZeroEdgeExtension>(*m, k, cv::BORDER_CONSTANT, seed++);
      expect_matches_filter2d<ReflectEdgeExtension>(*m, k, cv::BORDER_REFLECT_101, seed++);
      expect_matches_filter2d<SymmetricEdgeExtension>(*m, k, cv::BORDER_REFLECT, seed++);
    }
}

} // namespace
