// Tests of <vw/Image/Interpolation.h>: known answers of each mode, exactness on functions
// the mode reproduces, rounding for integer channels, edges, and prerasterized views
// interpolating the same values as the view itself.
#include <vw/Image/Interpolation.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelTypes.h>

#include <gtest/gtest.h>

#include <cmath>

#include "ViewTestSupport.h"

namespace {
using namespace vw;

ImageView<float> plane(int32 cols, int32 rows, float a, float b, float c) {
  ImageView<float> im(cols, rows);
  for (int32 y = 0; y < rows; ++y)
    for (int32 x = 0; x < cols; ++x) im(x, y) = a * x + b * y + c;
  return im;
}

TEST(Interpolation, NearestRoundsHalvesUp) {
  ImageView<float> im = plane(4, 3, 1, 10, 0);
  auto v = interpolate(im, NearestPixelInterpolation());
  EXPECT_EQ(v(1.49, 0.0), 1.0f);
  EXPECT_EQ(v(1.5, 0.5), 12.0f);
  EXPECT_EQ(v(-0.7, 2.4), 20.0f);  // constant extension
}

// Keys' kernel written from its definition, for a reference independent of the library's
// factored form.
double keys(double d) {
  double const a = -0.75, x = std::abs(d);
  if (x <= 1) return (a + 2) * x * x * x - (a + 3) * x * x + 1;
  if (x < 2) return a * x * x * x - 5 * a * x * x + 8 * a * x - 4 * a;
  return 0;
}

TEST(Interpolation, BilinearReproducesLinearFunctionsAndBicubicIsKeysKernel) {
  ImageView<float> im = plane(12, 10, 0.75f, -1.5f, 4.0f);
  for (int32 y = 0; y < 10; ++y)
    for (int32 x = 0; x < 12; ++x) im(x, y) += float((x * 7 + y * 3) % 5);  // not linear
  auto lin = interpolate(im, BilinearInterpolation());
  auto cub = interpolate(im, BicubicInterpolation());
  ImageView<float> ramp = plane(12, 10, 0.75f, -1.5f, 4.0f);
  auto ramp_lin = interpolate(ramp, BilinearInterpolation());
  for (double y = 1.0; y < 8.0; y += 0.37)
    for (double x = 1.0; x < 10.0; x += 0.41) {
      EXPECT_NEAR(ramp_lin(x, y), 0.75 * x - 1.5 * y + 4.0, 1e-5) << x << "," << y;
      double want = 0;
      int32 const x0 = int32(std::floor(x)), y0 = int32(std::floor(y));
      for (int32 j = y0 - 1; j <= y0 + 2; ++j)
        for (int32 i = x0 - 1; i <= x0 + 2; ++i) want += im(i, j) * keys(x - i) * keys(y - j);
      EXPECT_NEAR(cub(x, y), want, 1e-4) << x << "," << y;
    }
  EXPECT_NEAR(lin(3.5, 2.0), 0.5 * (im(3, 2) + im(4, 2)), 1e-5);
}

TEST(Interpolation, BicubicKnownAnswerOnAnImpulse) {
  ImageView<float> im(6, 6);
  im(2, 2) = 1.0f;
  auto cub = interpolate(im, BicubicInterpolation(), ZeroEdgeExtension());
  // Keys kernel, a = -0.75: W(0.5) = 0.59375, W(1.5) = -0.09375.
  EXPECT_NEAR(cub(2.5, 2.0), 0.59375f, 1e-6);
  EXPECT_NEAR(cub(3.5, 2.0), -0.09375f, 1e-6);
  EXPECT_NEAR(cub(2.5, 2.5), 0.59375f * 0.59375f, 1e-6);
  EXPECT_NEAR(cub(2.0, 2.0), 1.0f, 1e-6);
  EXPECT_NEAR(cub(3.0, 2.0), 0.0f, 1e-6);
  float w[4];
  BicubicInterpolation::weights(0.3f, w);
  EXPECT_NEAR(w[0] + w[1] + w[2] + w[3], 1.0f, 1e-6);
}

TEST(Interpolation, IntegerChannelsAreRoundedAndSaturated) {
  ImageView<uint8> im(2, 1);
  im(0, 0) = 0;
  im(1, 0) = 255;
  EXPECT_EQ(interpolate(im, BilinearInterpolation())(0.5, 0.0), 128);
  EXPECT_EQ(interpolate(im, BilinearInterpolation())(0.25, 0.0), 64);  // 63.75
  ImageView<uint8> step(4, 1);
  step(0, 0) = step(1, 0) = 0;
  step(2, 0) = step(3, 0) = 255;
  // The cubic kernel overshoots past 255 next to a step: saturated, not wrapped.
  auto cub = interpolate(step, BicubicInterpolation());
  EXPECT_EQ(cub(2.25, 0.0), 255);
  EXPECT_EQ(cub(0.75, 0.0), 0);
}

TEST(Interpolation, EdgesFollowTheExtensionMode) {
  ImageView<float> im = plane(3, 3, 1, 0, 1);  // 1 2 3 in every row
  EXPECT_NEAR(interpolate(im, BilinearInterpolation(), ZeroEdgeExtension())(-0.5, 1.0), 0.5f, 1e-6);
  EXPECT_NEAR(interpolate(im, BilinearInterpolation(), ConstantEdgeExtension())(-0.5, 1.0), 1.0f, 1e-6);
  EXPECT_NEAR(interpolate(im, BilinearInterpolation(), PeriodicEdgeExtension())(2.5, 1.0), 2.0f, 1e-6);
}

TEST(Interpolation, ColourPixelsAndPrerasterizedRegions) {
  ImageView<PixelRGB<float>> im(9, 7);
  for (int32 y = 0; y < 7; ++y)
    for (int32 x = 0; x < 9; ++x) im(x, y) = PixelRGB<float>(float(x * x), float(y), float(x * y));
  auto view = interpolate(im, BicubicInterpolation(), ReflectEdgeExtension());
  auto region = view.prerasterize(BBox2i(2, 1, 4, 3));
  for (double y = 1.0; y < 4.0; y += 0.25)
    for (double x = 2.0; x < 6.0; x += 0.3) {
      PixelRGB<float> const a = view(x, y), b = region(x, y);
      for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(a[c], b[c]);
    }
  EXPECT_NEAR(view(3.5, 2.0).g(), 2.0f, 1e-5);
  EXPECT_EQ(view(3, 2).r(), 9.0f);  // integer positions are the pixels
}

TEST(Interpolation, MixedCoordinateTypes) {
  ImageView<float> im = plane(4, 4, 1, 10, 0);  // x + 10 y
  auto interp = interpolate(im);
  // int and double (either way round), float and int: all interpolate.
  EXPECT_FLOAT_EQ(interp(1, 1.5), 1 + 15.0f);
  EXPECT_FLOAT_EQ(interp(1.5, 1), 1.5f + 10.0f);
  EXPECT_FLOAT_EQ(interp(1.25f, 2), 1.25f + 20.0f);
  EXPECT_FLOAT_EQ(interp(1, 1.5, 0), 1 + 15.0f);
  EXPECT_EQ(interp(2, 3), 32.0f);  // two integers read the pixel
}

TEST(Interpolation, SourceBboxKnownAnswers) {
  ImageView<float> const im = plane(10, 8, 1, 10, 0);
  BBox2i const out(2, 2, 3, 3);
  EXPECT_EQ(interpolate(im, NearestPixelInterpolation()).source_bbox(out), out);
  EXPECT_EQ(interpolate(im, BilinearInterpolation()).source_bbox(out), BBox2i(2, 2, 4, 4));
  EXPECT_EQ(interpolate(im, BicubicInterpolation()).source_bbox(out), BBox2i(1, 1, 6, 6));
  // At the edges: the extension maps the reach back into the image, or reads nothing.
  EXPECT_EQ(interpolate(im, BicubicInterpolation(), ConstantEdgeExtension()).source_bbox(BBox2i(8, 6, 2, 2)),
            BBox2i(7, 5, 3, 3));
  EXPECT_EQ(interpolate(im, BilinearInterpolation(), ZeroEdgeExtension()).source_bbox(BBox2i(12, 0, 3, 3)), BBox2i());
  EXPECT_EQ(interpolate(im).source_bbox(BBox2i()), BBox2i());
}

// With every child pixel outside source_bbox(out) a NaN, the view reads the same values
// inside out as without: at its pixels, through prerasterize (ViewTestSupport.h), and at real
// positions up to out.max() - 1.
template <class InterpT, class EdgeT> void check_source_bbox(InterpT, EdgeT) {
  ImageView<float> im(11, 9);
  for (int32 y = 0; y < 9; ++y)
    for (int32 x = 0; x < 11; ++x) im(x, y) = float((x * 7 + y * 13) % 17);
  auto make = [](auto const& c) { return interpolate(c, InterpT(), EdgeT()); };
  for (BBox2i const& out : test::source_bbox_regions(11, 9)) {
    test::expect_source_bbox_right(im, make, out, std::is_same_v<InterpT, NearestPixelInterpolation>);
    BBox2i const said = make(im).source_bbox(out);
    auto const all = make(im);
    auto const restricted = make(test::restricted_to(im, said));
    for (double y = out.min().y(); y <= out.max().y() - 1; y += 0.25)
      for (double x = out.min().x(); x <= out.max().x() - 1; x += 0.25) {
        float const want = all(x, y), got = restricted(x, y);
        ASSERT_TRUE(got == want || (std::isnan(got) && std::isnan(want))) << out << " at " << x << "," << y;
      }
  }
}

TEST(Interpolation, SourceBboxHoldsWhatEveryReadInsideTheRegionReads) {
  check_source_bbox(NearestPixelInterpolation(), ConstantEdgeExtension());
  check_source_bbox(BilinearInterpolation(), ConstantEdgeExtension());
  check_source_bbox(BilinearInterpolation(), ZeroEdgeExtension());
  check_source_bbox(BicubicInterpolation(), ReflectEdgeExtension());
  check_source_bbox(BicubicInterpolation(), PeriodicEdgeExtension());
}

} // namespace
