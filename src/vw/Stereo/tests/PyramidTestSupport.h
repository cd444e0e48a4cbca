// Textured stereo pairs for the pyramid and CorrelatorView tests: a procedural texture with
// detail at every scale (value noise over cells of 1 to 32 pixels), so every pyramid level
// has something to match, and pairs shifted by known integer disparities.
#ifndef VW_STEREO_TESTS_PYRAMID_TEST_SUPPORT_H
#define VW_STEREO_TESTS_PYRAMID_TEST_SUPPORT_H

#include <vw/Image/ImageView.h>
#include <vw/Image/PixelMask.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Math/Vector.h>

#include <cmath>
#include <cstdint>
#include <functional>

namespace vw::stereo::test {

/// A value in [0, 1) that depends only on the integers (x, y, seed).
inline float hash_noise(int64_t x, int64_t y, uint32_t seed) {
  uint64_t h = uint64_t(x) * 0x9E3779B97F4A7C15ull ^ (uint64_t(y) + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
  h ^= seed * 0x165667B19E3779F9ull;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return float(h >> 40) / float(1u << 24);
}

/// The texture at (x, y): the sum of six octaves of bilinear value noise, in [0, 1).
inline float texture(int64_t x, int64_t y, uint32_t seed = 1) {
  float sum = 0;
  for (int o = 0; o < 6; ++o) {
    int64_t const cell = int64_t(1) << o;
    int64_t const cx = x >= 0 ? x / cell : -((-x + cell - 1) / cell), cy = y >= 0 ? y / cell : -((-y + cell - 1) / cell);
    float const fx = float(x - cx * cell) / float(cell), fy = float(y - cy * cell) / float(cell);
    uint32_t const s = seed * 7 + uint32_t(o);
    float const top = (1 - fx) * hash_noise(cx, cy, s) + fx * hash_noise(cx + 1, cy, s);
    float const bottom = (1 - fx) * hash_noise(cx, cy + 1, s) + fx * hash_noise(cx + 1, cy + 1, s);
    sum += (1 - fy) * top + fy * bottom;
  }
  return sum / 6;
}

struct StereoPair {
  ImageView<PixelGray<float>> left, right;
};

/// left(x, y) = texture(x, y), right(x, y) = texture(x - dx(x), y - dy): left(x, y) matches
/// right(x + d, y + dy) wherever the disparity does not change within a kernel. `dx_of` gives
/// the disparity at each right-image column (a constant for a plain shift).
inline StereoPair shifted_pair(int cols, int rows, std::function<int(int)> const& dx_of_right_x, int dy) {
  StereoPair p{ImageView<PixelGray<float>>(cols, rows), ImageView<PixelGray<float>>(cols, rows)};
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      p.left(x, y) = PixelGray<float>(texture(x, y));
      p.right(x, y) = PixelGray<float>(texture(x - dx_of_right_x(x), y - dy));
    }
  return p;
}
inline StereoPair shifted_pair(int cols, int rows, int dx, int dy) {
  return shifted_pair(cols, rows, [dx](int) { return dx; }, dy);
}

/// The share of the pixels of `box` where d is valid and equals (dx, dy).
inline double share_equal(ImageView<PixelMask<Vector2f>> const& d, BBox2i const& box, float dx, float dy) {
  long good = 0;
  for (int y = box.min().y(); y < box.max().y(); ++y)
    for (int x = box.min().x(); x < box.max().x(); ++x)
      good += d(x, y).valid() && d(x, y).child().x() == dx && d(x, y).child().y() == dy;
  return double(good) / double(box.area());
}

/// A uint8 mask of cols × rows with every pixel valid (255).
inline ImageView<uint8> all_valid(int cols, int rows) {
  ImageView<uint8> m(cols, rows);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) m(x, y) = 255;
  return m;
}

}  // namespace vw::stereo::test

#endif  // VW_STEREO_TESTS_PYRAMID_TEST_SUPPORT_H
