// Tests of <vw/Image/PixelConvert.h>: color conversions, pixel_cast and the rescaling casts.
#include <vw/Image/PixelTypes.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <type_traits>

namespace {
using namespace vw;

template <class P> void expect_near(P const& a, P const& b, double tol) {
  for (std::size_t i = 0; i < PixelNumChannels_v<P>; ++i)
    EXPECT_NEAR(double(a[i]), double(b[i]), tol) << "channel " << i << ": " << a << " vs " << b;
}

// ---- Gray and RGB, with and without alpha --------------------------------------------------

TEST(PixelConvert, RGBToGrayWeights) {
  EXPECT_FLOAT_EQ(PixelGray<float>(PixelRGB<float>(1, 0, 0)).v(), 0.299f);
  EXPECT_FLOAT_EQ(PixelGray<float>(PixelRGB<float>(0, 1, 0)).v(), 0.587f);
  EXPECT_FLOAT_EQ(PixelGray<float>(PixelRGB<float>(0, 0, 1)).v(), 0.114f);
  EXPECT_DOUBLE_EQ(PixelGray<double>(PixelRGB<double>(0.2, 0.4, 0.6)).v(),
                   0.299 * 0.2 + 0.587 * 0.4 + 0.114 * 0.6);
  // uint8 as OpenCV 4's cvtColor(COLOR_RGB2GRAY): 15-bit fixed point, rounded.
  EXPECT_EQ(PixelGray<uint8>(PixelRGB<uint8>(255, 0, 0)).v(), 76);
  EXPECT_EQ(PixelGray<uint8>(PixelRGB<uint8>(0, 255, 0)).v(), 150);
  EXPECT_EQ(PixelGray<uint8>(PixelRGB<uint8>(0, 0, 255)).v(), 29);
  EXPECT_EQ(PixelGray<uint8>(PixelRGB<uint8>(255, 255, 255)).v(), 255);
  EXPECT_EQ(PixelGray<uint8>(PixelRGB<uint8>(10, 200, 30)).v(), 124);  // 123.81 rounds up
  EXPECT_EQ(PixelGray<uint16>(PixelRGB<uint16>(65535, 0, 0)).v(), 19596);  // 19596.2
  // Other integers round to nearest.
  EXPECT_EQ(PixelGray<int16>(PixelRGB<int16>(32767, 0, 0)).v(), 9797);
  EXPECT_EQ(PixelGray<int32>(PixelRGB<int32>(1000, 1000, 1000)).v(), 1000);
}

TEST(PixelConvert, GrayToRGBReplicates) {
  PixelRGB<float> p = PixelGray<float>(0.5f);  // implicit: same channel type
  EXPECT_EQ(p, PixelRGB<float>(0.5f, 0.5f, 0.5f));
  EXPECT_EQ(PixelRGB<uint8>(PixelGrayA<uint8>(7, 9)), PixelRGB<uint8>(7, 7, 7));
  EXPECT_EQ(PixelRGBA<uint8>(PixelGrayA<uint8>(7, 9)), PixelRGBA<uint8>(7, 7, 7, 9));
}

TEST(PixelConvert, DroppingAlphaDropsTheChannel) {
  // Premultiplied alpha: dropping it composites onto black.
  EXPECT_EQ(PixelRGB<uint8>(PixelRGBA<uint8>(10, 20, 30, 128)), PixelRGB<uint8>(10, 20, 30));
  EXPECT_EQ(PixelGray<float>(PixelGrayA<float>(0.25f, 0.5f)), PixelGray<float>(0.25f));
  EXPECT_EQ(PixelGray<uint8>(PixelRGBA<uint8>(255, 0, 0, 9)), PixelGray<uint8>(76));
  EXPECT_EQ(PixelGrayA<uint8>(PixelRGBA<uint8>(255, 0, 0, 9)), PixelGrayA<uint8>(76, 9));
}

TEST(PixelConvert, AddingAlphaIsOpaque) {
  EXPECT_EQ(PixelRGBA<uint8>(PixelRGB<uint8>(1, 2, 3)), PixelRGBA<uint8>(1, 2, 3, 255));
  EXPECT_EQ(PixelRGBA<float>(PixelRGB<float>(1, 2, 3)), PixelRGBA<float>(1, 2, 3, 1));
  EXPECT_EQ(PixelGrayA<uint16>(PixelGray<uint16>(5)), PixelGrayA<uint16>(5, 65535));
  EXPECT_EQ(PixelRGBA<uint8>(PixelGray<uint8>(5)), PixelRGBA<uint8>(5, 5, 5, 255));
  EXPECT_EQ(PixelGrayA<float>(PixelRGB<float>(1, 1, 1)).a(), 1.0f);
}

// ---- HSV ------------------------------------------------------------------------------------

TEST(PixelConvert, RGBToHSVKnownAnswers) {
  EXPECT_EQ(PixelHSV<uint8>(PixelRGB<uint8>(255, 0, 0)), PixelHSV<uint8>(0, 255, 255));
  EXPECT_EQ(PixelHSV<uint8>(PixelRGB<uint8>(0, 255, 0)), PixelHSV<uint8>(85, 255, 255));
  EXPECT_EQ(PixelHSV<uint8>(PixelRGB<uint8>(0, 0, 255)), PixelHSV<uint8>(170, 255, 255));
  EXPECT_EQ(PixelHSV<uint8>(PixelRGB<uint8>(0, 0, 0)), PixelHSV<uint8>(0, 0, 0));
  EXPECT_EQ(PixelHSV<uint8>(PixelRGB<uint8>(128, 128, 128)), PixelHSV<uint8>(0, 0, 128));
  expect_near(PixelHSV<float>(PixelRGB<float>(1, 0, 0)), PixelHSV<float>(0, 1, 1), 1e-7);
  expect_near(PixelHSV<float>(PixelRGB<float>(1, 1, 0)), PixelHSV<float>(1 / 6.f, 1, 1), 1e-7);
  expect_near(PixelHSV<float>(PixelRGB<float>(0, 1, 1)), PixelHSV<float>(0.5f, 1, 1), 1e-7);
  expect_near(PixelHSV<float>(PixelRGB<float>(1, 0, 1)), PixelHSV<float>(5 / 6.f, 1, 1), 1e-7);
  expect_near(PixelHSV<double>(PixelRGB<double>(0.5, 0.25, 0.25)), PixelHSV<double>(0, 0.5, 0.5),
              1e-12);
}

TEST(PixelConvert, HSVRoundTrip) {
  for (float r : {0.f, 0.1f, 0.5f, 1.f})
    for (float g : {0.f, 0.3f, 0.9f})
      for (float b : {0.f, 0.2f, 0.7f, 1.f}) {
        PixelRGB<float> rgb(r, g, b);
        PixelHSV<float> hsv = rgb;
        PixelRGB<float> back = hsv;
        expect_near(back, rgb, 1e-6);
      }
  EXPECT_EQ(PixelRGB<uint8>(PixelHSV<uint8>(85, 255, 255)), PixelRGB<uint8>(0, 255, 0));
  // A whole turn is hue 0 again.
  expect_near(PixelRGB<float>(PixelHSV<float>(1, 1, 1)), PixelRGB<float>(1, 0, 0), 1e-6);
}

// ---- XYZ ------------------------------------------------------------------------------------

TEST(PixelConvert, RGBToXYZMatchesSRGB) {
  // Published sRGB (IEC 61966-2-1) primaries and D65 white, on linear RGB.
  expect_near(PixelXYZ<float>(PixelRGB<float>(1, 0, 0)), PixelXYZ<float>(0.4124f, 0.2126f, 0.0193f),
              1e-6);
  expect_near(PixelXYZ<float>(PixelRGB<float>(0, 1, 0)), PixelXYZ<float>(0.3576f, 0.7152f, 0.1192f),
              1e-6);
  expect_near(PixelXYZ<float>(PixelRGB<float>(0, 0, 1)), PixelXYZ<float>(0.1805f, 0.0722f, 0.9505f),
              1e-6);
  expect_near(PixelXYZ<double>(PixelRGB<double>(1, 1, 1)), PixelXYZ<double>(0.9505, 1.0, 1.0890),
              1e-12);
  // Integer channels scale by the channel maximum and round.
  EXPECT_EQ(PixelXYZ<uint8>(PixelRGB<uint8>(255, 0, 0)), PixelXYZ<uint8>(105, 54, 5));
}

TEST(PixelConvert, XYZRoundTripAndInverseMatrix) {
  // The computed inverse agrees with the standard's published one to its four decimals.
  EXPECT_NEAR(kXYZToLinearSRGB.v[0][0], 3.2406, 2e-4);
  EXPECT_NEAR(kXYZToLinearSRGB.v[0][1], -1.5372, 2e-4);
  EXPECT_NEAR(kXYZToLinearSRGB.v[1][1], 1.8758, 2e-4);
  EXPECT_NEAR(kXYZToLinearSRGB.v[2][2], 1.0570, 2e-4);
  for (double r : {0.0, 0.25, 1.0})
    for (double g : {0.0, 0.5, 1.0}) {
      PixelRGB<double> rgb(r, g, 0.75);
      PixelRGB<double> back = PixelXYZ<double>(rgb);
      expect_near(back, rgb, 1e-12);
    }
  // uint8 XYZ quantizes: a round trip is within one step.
  expect_near(PixelRGB<uint8>(PixelXYZ<uint8>(PixelRGB<uint8>(200, 100, 50))),
              PixelRGB<uint8>(200, 100, 50), 1.0);
}

TEST(PixelConvert, ThroughRGB) {
  expect_near(PixelGray<float>(PixelHSV<float>(0.3f, 0, 0.5f)), PixelGray<float>(0.5f), 1e-6);
  expect_near(PixelHSV<double>(PixelXYZ<double>(PixelRGB<double>(1, 0, 0))),
              PixelHSV<double>(0, 1, 1), 1e-12);
  expect_near(PixelXYZ<float>(PixelGray<float>(1)), PixelXYZ<float>(0.9505f, 1, 1.089f), 1e-6);
  EXPECT_EQ(PixelRGBA<uint8>(PixelHSV<uint8>(0, 255, 255)), PixelRGBA<uint8>(255, 0, 0, 255));
  EXPECT_EQ(PixelHSV<uint8>(PixelRGBA<uint8>(255, 0, 0, 3)), PixelHSV<uint8>(0, 255, 255));
}

// ---- pixel_cast / convert_pixel ----------------------------------------------------------------

TEST(PixelConvert, PixelCast) {
  // No rescaling: the numbers stay, the channel type changes.
  auto f = pixel_cast<PixelRGB<float>>(PixelRGB<uint8>(255, 0, 3));
  static_assert(std::is_same_v<decltype(f), PixelRGB<float>>);
  EXPECT_EQ(f, PixelRGB<float>(255, 0, 3));
  EXPECT_EQ(pixel_cast<PixelRGBA<float>>(PixelRGB<uint8>(1, 2, 3)), PixelRGBA<float>(1, 2, 3, 1));
  EXPECT_EQ(pixel_cast<PixelGray<uint8>>(PixelRGB<uint8>(255, 0, 0)), PixelGray<uint8>(76));
  EXPECT_EQ(convert_pixel<PixelRGB<uint8>>(PixelGray<uint8>(4)), PixelRGB<uint8>(4, 4, 4));
  // A scalar converts as a gray pixel, and a color to a scalar through gray.
  EXPECT_EQ(pixel_cast<PixelRGB<float>>(0.5f), PixelRGB<float>(0.5f, 0.5f, 0.5f));
  EXPECT_FLOAT_EQ(pixel_cast<float>(PixelRGB<float>(1, 0, 0)), 0.299f);
  EXPECT_EQ(pixel_cast<double>(3), 3.0);
  EXPECT_EQ(pixel_cast<Vector3f>(Vector3(1, 2, 3)), Vector3f(1, 2, 3));
}

// ---- Rescaling casts -------------------------------------------------------------------------

TEST(PixelConvert, ChannelCastRescale) {
  EXPECT_EQ(pixel_channel_cast_rescale<float>(PixelGray<uint8>(255)).v(), 1.0f);
  EXPECT_EQ(pixel_channel_cast_rescale<float>(uint8(0)), 0.0f);
  EXPECT_FLOAT_EQ(pixel_channel_cast_rescale<float>(uint8(51)), 0.2f);
  EXPECT_EQ(pixel_channel_cast_rescale<uint8>(PixelGray<float>(0.5f)).v(), 128);
  EXPECT_EQ(pixel_channel_cast_rescale<uint8>(1.0f), 255);
  EXPECT_EQ(pixel_channel_cast_rescale<uint8>(1.5f), 255);   // saturates
  EXPECT_EQ(pixel_channel_cast_rescale<uint8>(-0.5f), 0);
  EXPECT_EQ(pixel_channel_cast_rescale<uint16>(uint8(255)), 65535);
  EXPECT_EQ(pixel_channel_cast_rescale<uint16>(uint8(1)), 257);
  EXPECT_EQ(pixel_channel_cast_rescale<uint8>(uint16(65535)), 255);
  EXPECT_EQ(pixel_channel_cast_rescale<uint8>(uint16(257)), 1);
  EXPECT_EQ(pixel_channel_cast_rescale<uint8>(uint16(128)), 0);
  EXPECT_EQ(pixel_channel_cast_rescale<int16>(uint8(255)), 32767);
  EXPECT_EQ(pixel_channel_cast_rescale<float>(int16(32767)), 1.0f);
  EXPECT_EQ(pixel_channel_cast_rescale<int16>(1.0f), 32767);
  EXPECT_EQ(pixel_channel_cast_rescale<int16>(-1.0f), -32767);
  EXPECT_EQ(pixel_channel_cast_rescale<uint8>(int16(-5)), 0);
  EXPECT_EQ(pixel_channel_cast_rescale<uint32>(1.0), std::numeric_limits<uint32>::max());
  EXPECT_EQ(pixel_channel_cast_rescale<uint64>(1.0), std::numeric_limits<uint64>::max());
  EXPECT_EQ(pixel_channel_cast_rescale<float>(0.25), 0.25f);
  auto rgb = pixel_channel_cast_rescale<float>(PixelRGB<uint8>(255, 0, 51));
  static_assert(std::is_same_v<decltype(rgb), PixelRGB<float>>);
  EXPECT_EQ(rgb.r(), 1.0f);
  EXPECT_EQ(rgb.g(), 0.0f);
  EXPECT_FLOAT_EQ(rgb.b(), 0.2f);
}

TEST(PixelConvert, PixelCastRescale) {
  expect_near(pixel_cast_rescale<PixelHSV<float>>(PixelRGB<uint8>(255, 0, 0)),
              PixelHSV<float>(0, 1, 1), 1e-7);
  EXPECT_EQ(pixel_cast_rescale<PixelGray<uint8>>(PixelRGB<float>(1, 0, 0)), PixelGray<uint8>(76));
  EXPECT_EQ(pixel_cast_rescale<PixelRGBA<float>>(PixelRGB<uint8>(255, 0, 0)),
            PixelRGBA<float>(1, 0, 0, 1));
  EXPECT_EQ(pixel_cast_rescale<PixelRGB<uint16>>(PixelRGB<uint8>(255, 1, 0)),
            PixelRGB<uint16>(65535, 257, 0));
  EXPECT_EQ(pixel_cast_rescale<PixelRGB<uint8>>(PixelGrayA<float>(0.5f, 1)),
            PixelRGB<uint8>(128, 128, 128));
}

} // namespace
