// Shared by the Bayer tests: mosaicing a colour image, a plain bilinear demosaic to compare
// with, and PSNR.
#ifndef VW_CAMERA_TESTS_BAYERTESTUTILS_H
#define VW_CAMERA_TESTS_BAYERTESTUTILS_H

#include <vw/Camera/BayerFilter.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelArithmetic.h>
#include <vw/Image/PixelColor.h>

#include <cmath>
#include <cstdint>

namespace vw::camera::test {

/// The Bayer mosaic of `rgb`: each pixel keeps the one channel `pattern` samples there.
template <class T> ImageView<T> mosaic(ImageView<PixelRGB<T>> const& rgb, BayerPattern pattern) {
  ImageView<T> out(rgb.cols(), rgb.rows());
  for (int32 y = 0; y < rgb.rows(); ++y)
    for (int32 x = 0; x < rgb.cols(); ++x) out(x, y) = rgb(x, y)[bayer_color(pattern, x, y)];
  return out;
}

/// Bilinear demosaicing (each missing colour the mean of its samples among the 8
/// neighbours), written independently of the library, with the same reflection at edges.
inline ImageView<PixelRGB<uint8_t>> bilinear_demosaic(ImageView<uint8_t> const& m, BayerPattern pattern) {
  int32 const W = m.cols(), H = m.rows();
  auto refl = [](int32 i, int32 n) { return i < 0 ? -i : i >= n ? 2 * (n - 1) - i : i; };
  ImageView<PixelRGB<uint8_t>> out(W, H);
  for (int32 y = 0; y < H; ++y)
    for (int32 x = 0; x < W; ++x) {
      int const here = bayer_color(pattern, x, y);
      for (int c = 0; c < 3; ++c) {
        if (c == here) {
          out(x, y)[c] = m(x, y);
          continue;
        }
        int sum = 0, n = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            if (bayer_color(pattern, x + dx, y + dy) == c) sum += m(refl(x + dx, W), refl(y + dy, H)), ++n;
        out(x, y)[c] = uint8_t((2 * sum + n) / (2 * n));  // rounded mean
      }
    }
  return out;
}

/// PSNR in dB of b against a (8-bit peak), over the pixels at least `border` from the edges.
template <class PA, class PB> double psnr(ImageView<PA> const& a, ImageView<PB> const& b, int32 border) {
  double se = 0;
  std::size_t n = 0;
  for (int32 y = border; y < a.rows() - border; ++y)
    for (int32 x = border; x < a.cols() - border; ++x)
      for (int c = 0; c < 3; ++c) {
        double const d = double(a(x, y)[c]) - double(b(x, y)[c]);
        se += d * d, ++n;
      }
  return 10 * std::log10(255.0 * 255.0 / (se / double(n)));
}

} // namespace vw::camera::test

#endif // VW_CAMERA_TESTS_BAYERTESTUTILS_H
