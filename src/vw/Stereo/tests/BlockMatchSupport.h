// Test images for the block correlators: random textures and exact shifts of them.
#ifndef VW_STEREO_TESTS_BLOCK_MATCH_SUPPORT_H
#define VW_STEREO_TESTS_BLOCK_MATCH_SUPPORT_H

#include <vw/Image/ImageView.h>
#include <vw/Image/PixelMask.h>
#include <vw/Math/Vector.h>

#include <cstdint>
#include <random>

namespace vw::stereo::test {

/// Uniform random gray levels in [0, 1) at 8-bit steps (seeded, so reproducible).
inline ImageView<float> random_texture(int cols, int rows, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> level(0, 255);
  ImageView<float> out(cols, rows);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) out(x, y) = float(level(rng)) / 255.0f;
  return out;
}

/// The right image of a constant disparity (dx, dy): right(x + dx, y + dy) = left(x, y); the
/// pixels with no source get fresh random values.
inline ImageView<float> shifted(ImageView<float> const& left, int dx, int dy, unsigned seed) {
  ImageView<float> out = random_texture(left.cols(), left.rows(), seed);
  for (int y = 0; y < left.rows(); ++y)
    for (int x = 0; x < left.cols(); ++x) {
      int const xr = x + dx, yr = y + dy;
      if (xr >= 0 && yr >= 0 && xr < left.cols() && yr < left.rows()) out(xr, yr) = left(x, y);
    }
  return out;
}

/// Number of pixels where the two disparity maps differ (validity or value).
inline int count_differences(ImageView<PixelMask<Vector2f>> const& a, ImageView<PixelMask<Vector2f>> const& b) {
  int n = 0;
  for (int y = 0; y < a.rows(); ++y)
    for (int x = 0; x < a.cols(); ++x) {
      if (a(x, y).valid() != b(x, y).valid()) ++n;
      else if (a(x, y).valid() && a(x, y).child() != b(x, y).child()) ++n;
    }
  return n;
}

}  // namespace vw::stereo::test

#endif  // VW_STEREO_TESTS_BLOCK_MATCH_SUPPORT_H
