// convolution_filter picks the FFT for large kernels and the spatial loops for small ones,
// once per view: both give the same sums; spatial results are identical for every tiling,
// FFT results agree across tilings to floating-point rounding.
#include <vw/Image/Filter.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/Rasterize.h>

#include <gtest/gtest.h>

#include "ViewTestSupport.h"

#include <cmath>
#include <random>

namespace {
using namespace vw;

ImageView<float> noise(int32 cols, int32 rows, unsigned seed) { return test::random_image(cols, rows, seed); }

TEST(ConvolutionChoice, SmallKernelsStaySpatialLargeOnesUseTheFFT) {
  ImageView<float> const im = noise(300, 200, 1);
  EXPECT_FALSE(convolution_filter(im, noise(5, 5, 2)).uses_fft());
  auto const big = noise(41, 37, 3);
  auto const view = convolution_filter(im, big, ReflectEdgeExtension());
  EXPECT_TRUE(view.uses_fft());
  // The same sums as the direct loop, written here.
  ImageView<float> out = view;
  for (auto [x, y] : {std::pair{0, 0}, {150, 100}, {299, 199}, {17, 180}}) {
    double sum = 0;
    for (int32 v = 0; v < big.rows(); ++v)
      for (int32 u = 0; u < big.cols(); ++u)
        sum += big(u, v) * im(ReflectEdgeExtension::map(x + 20 - u, 300), ReflectEdgeExtension::map(y + 18 - v, 200));
    EXPECT_NEAR(out(x, y), sum, 1e-4 * std::abs(sum) + 1e-4) << x << "," << y;
  }
  // Tiled and cropped rasterizations agree to rounding: each tile is transformed in blocks
  // sized for it, so sums are ordered differently (the spatial loops are exact).
  ImageView<float> tiled(300, 200);
  RasterizeOptions options;
  options.num_threads = 3;
  options.tile_size = Vector2i(0, 7);
  rasterize(view, tiled, options);
  ImageView<float> part = crop(view, 40, 50, 100, 60);
  for (int32 y = 0; y < 200; ++y)
    for (int32 x = 0; x < 300; ++x) ASSERT_NEAR(tiled(x, y), out(x, y), 2e-6 * std::abs(out(x, y)) + 1e-6);
  for (int32 y = 0; y < 60; ++y)
    for (int32 x = 0; x < 100; ++x) ASSERT_NEAR(part(x, y), out(x + 40, y + 50), 2e-6 * std::abs(out(x + 40, y + 50)) + 1e-6);
}

TEST(ConvolutionChoice, MaskedPixelsAlwaysUseTheSpatialLoops) {
  ImageView<PixelMask<float>> im(20, 20);
  EXPECT_FALSE(convolution_filter(im, noise(41, 41, 4)).uses_fft());
}

} // namespace
