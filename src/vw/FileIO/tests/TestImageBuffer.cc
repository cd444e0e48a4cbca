// convert() between ImageBuffers: channel types with and without rescaling, color formats,
// alpha, and size checks.
#include <vw/FileIO/ImageBuffer.h>
#include <vw/Core/Exception.h>

#include <gtest/gtest.h>

using namespace vw;

TEST(ImageBuffer, FormatTraits) {
  EXPECT_EQ(PixelFormatID_v<float>, VW_PIXEL_SCALAR);
  EXPECT_EQ(PixelFormatID_v<PixelGray<uint8>>, VW_PIXEL_GRAY);
  EXPECT_EQ(PixelFormatID_v<PixelGrayA<float>>, VW_PIXEL_GRAYA);
  EXPECT_EQ(PixelFormatID_v<PixelRGB<uint16>>, VW_PIXEL_RGB);
  EXPECT_EQ(PixelFormatID_v<PixelRGBA<double>>, VW_PIXEL_RGBA);
  EXPECT_EQ(ChannelTypeID_v<uint8>, VW_CHANNEL_UINT8);
  EXPECT_EQ(ChannelTypeID_v<int16>, VW_CHANNEL_INT16);
  EXPECT_EQ(ChannelTypeID_v<double>, VW_CHANNEL_FLOAT64);
  EXPECT_EQ(channel_size(VW_CHANNEL_UINT16), 2u);
  EXPECT_EQ(channel_size(VW_CHANNEL_FLOAT64), 8u);
  EXPECT_EQ(num_channels(VW_PIXEL_RGBA), 4);
  EXPECT_EQ(num_channels(VW_PIXEL_GRAYA), 2);
  EXPECT_STREQ(pixel_format_name(VW_PIXEL_RGB), "RGB");
  EXPECT_STREQ(channel_type_name(VW_CHANNEL_FLOAT32), "FLOAT32");
}

TEST(ImageBuffer, Uint8ToFloatRescaled) {
  ImageView<PixelGray<uint8>> src(3, 1);
  src(0, 0) = PixelGray<uint8>(0);
  src(1, 0) = PixelGray<uint8>(255);
  src(2, 0) = PixelGray<uint8>(51);
  ImageView<PixelGray<float>> dst(3, 1);
  convert(image_buffer_of(dst), image_buffer_of(src), true);
  EXPECT_FLOAT_EQ(dst(0, 0).v(), 0.0f);
  EXPECT_FLOAT_EQ(dst(1, 0).v(), 1.0f);
  EXPECT_FLOAT_EQ(dst(2, 0).v(), 0.2f);
  // And back, exactly.
  ImageView<PixelGray<uint8>> back(3, 1);
  convert(image_buffer_of(back), image_buffer_of(dst), true);
  for (int x = 0; x < 3; ++x) EXPECT_EQ(back(x, 0).v(), src(x, 0).v());
}

TEST(ImageBuffer, CastWithoutRescale) {
  ImageView<float> src(2, 1);
  src(0, 0) = 3.4f;
  src(1, 0) = 300.0f;
  ImageView<uint8> dst(2, 1);
  convert(image_buffer_of(dst), image_buffer_of(src), false);
  EXPECT_EQ(dst(0, 0), 3);
  EXPECT_EQ(dst(1, 0), 255);  // saturated
}

TEST(ImageBuffer, Uint8ToUint16Rescaled) {
  ImageView<PixelRGB<uint8>> src(1, 1);
  src(0, 0) = PixelRGB<uint8>(1, 128, 255);
  ImageView<PixelRGB<uint16>> dst(1, 1);
  convert(image_buffer_of(dst), image_buffer_of(src), true);
  EXPECT_EQ(dst(0, 0).r(), 257);
  EXPECT_EQ(dst(0, 0).g(), 128 * 257);
  EXPECT_EQ(dst(0, 0).b(), 65535);
}

TEST(ImageBuffer, RGBToGrayAUsesWeightsAndOpaqueAlpha) {
  ImageView<PixelRGB<uint8>> src(1, 1);
  src(0, 0) = PixelRGB<uint8>(255, 0, 0);
  ImageView<PixelGrayA<float>> dst(1, 1);
  convert(image_buffer_of(dst), image_buffer_of(src), true);
  EXPECT_NEAR(dst(0, 0).v(), 0.299f, 1e-6);
  EXPECT_FLOAT_EQ(dst(0, 0).a(), 1.0f);
}

TEST(ImageBuffer, DroppingAlphaCompositesOntoBlack) {
  // Premultiplied: the color channels are kept as they are, the alpha is dropped.
  ImageView<PixelRGBA<uint8>> src(1, 1);
  src(0, 0) = PixelRGBA<uint8>(10, 20, 30, 40);
  ImageView<PixelRGB<uint8>> dst(1, 1);
  convert(image_buffer_of(dst), image_buffer_of(src), true);
  EXPECT_EQ(dst(0, 0), PixelRGB<uint8>(10, 20, 30));
  ImageView<PixelGray<uint8>> gray(1, 1);
  ImageView<PixelGrayA<uint8>> ga(1, 1);
  ga(0, 0) = PixelGrayA<uint8>(7, 9);
  convert(image_buffer_of(gray), image_buffer_of(ga), true);
  EXPECT_EQ(gray(0, 0).v(), 7);
}

TEST(ImageBuffer, GrayToRGBAOpaque) {
  ImageView<PixelGray<uint16>> src(1, 1);
  src(0, 0) = PixelGray<uint16>(1000);
  ImageView<PixelRGBA<uint16>> dst(1, 1);
  convert(image_buffer_of(dst), image_buffer_of(src), false);
  EXPECT_EQ(dst(0, 0), PixelRGBA<uint16>(1000, 1000, 1000, 65535));
}

TEST(ImageBuffer, SizeMismatchIsArgumentErr) {
  ImageView<uint8> a(2, 2), b(2, 3);
  EXPECT_THROW(convert(image_buffer_of(a), image_buffer_of(b), true), ArgumentErr);
}

TEST(ImageBuffer, PlanesConvertOneByOne) {
  ImageView<uint8> src(2, 1, 2);
  src(0, 0, 0) = 0; src(1, 0, 0) = 255; src(0, 0, 1) = 51; src(1, 0, 1) = 102;
  ImageView<double> dst(2, 1, 2);
  convert(image_buffer_of(dst), image_buffer_of(src), true);
  EXPECT_DOUBLE_EQ(dst(1, 0, 0), 1.0);
  EXPECT_DOUBLE_EQ(dst(0, 0, 1), 0.2);
  EXPECT_DOUBLE_EQ(dst(1, 0, 1), 0.4);
}
