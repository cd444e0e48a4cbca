// Run-time descriptions of pixel formats and channel types, for image data whose type is
// known only when a file is opened, and the traits mapping compile-time pixel types to them.
#ifndef VW_FILEIO_PIXELFORMAT_H
#define VW_FILEIO_PIXELFORMAT_H

#include <vw/FundamentalTypes.h>
#include <vw/Image/PixelTypes.h>

#include <cstddef>
#include <string>

namespace vw {

enum PixelFormatEnum {
  VW_PIXEL_UNKNOWN = 0,
  VW_PIXEL_SCALAR,
  VW_PIXEL_GRAY,
  VW_PIXEL_GRAYA,
  VW_PIXEL_RGB,
  VW_PIXEL_RGBA,
  VW_PIXEL_HSV,
  VW_PIXEL_XYZ
};

enum ChannelTypeEnum {
  VW_CHANNEL_UNKNOWN = 0,
  VW_CHANNEL_INT8,
  VW_CHANNEL_UINT8,
  VW_CHANNEL_INT16,
  VW_CHANNEL_UINT16,
  VW_CHANNEL_INT32,
  VW_CHANNEL_UINT32,
  VW_CHANNEL_INT64,
  VW_CHANNEL_UINT64,
  VW_CHANNEL_FLOAT32,
  VW_CHANNEL_FLOAT64
};

/// Bytes per channel value (0 for VW_CHANNEL_UNKNOWN).
std::size_t channel_size(ChannelTypeEnum type);
/// Channels per pixel (0 for VW_PIXEL_UNKNOWN).
int32 num_channels(PixelFormatEnum format);
/// Names for messages: "UINT8", "RGBA", ...
char const* channel_type_name(ChannelTypeEnum type);
char const* pixel_format_name(PixelFormatEnum format);
bool channel_type_is_float(ChannelTypeEnum type);
bool pixel_format_has_alpha(PixelFormatEnum format);

/// The channel type enum of a C++ channel type (VW_CHANNEL_UNKNOWN if none).
template <class T> struct ChannelTypeID { static constexpr ChannelTypeEnum value = VW_CHANNEL_UNKNOWN; };
template <> struct ChannelTypeID<int8> { static constexpr ChannelTypeEnum value = VW_CHANNEL_INT8; };
template <> struct ChannelTypeID<uint8> { static constexpr ChannelTypeEnum value = VW_CHANNEL_UINT8; };
template <> struct ChannelTypeID<int16> { static constexpr ChannelTypeEnum value = VW_CHANNEL_INT16; };
template <> struct ChannelTypeID<uint16> { static constexpr ChannelTypeEnum value = VW_CHANNEL_UINT16; };
template <> struct ChannelTypeID<int32> { static constexpr ChannelTypeEnum value = VW_CHANNEL_INT32; };
template <> struct ChannelTypeID<uint32> { static constexpr ChannelTypeEnum value = VW_CHANNEL_UINT32; };
template <> struct ChannelTypeID<int64> { static constexpr ChannelTypeEnum value = VW_CHANNEL_INT64; };
template <> struct ChannelTypeID<uint64> { static constexpr ChannelTypeEnum value = VW_CHANNEL_UINT64; };
template <> struct ChannelTypeID<float32> { static constexpr ChannelTypeEnum value = VW_CHANNEL_FLOAT32; };
template <> struct ChannelTypeID<float64> { static constexpr ChannelTypeEnum value = VW_CHANNEL_FLOAT64; };
template <class T> inline constexpr ChannelTypeEnum ChannelTypeID_v = ChannelTypeID<T>::value;

/// The pixel format enum of a pixel type: a plain channel type is VW_PIXEL_SCALAR.
template <class P> struct PixelFormatID {
  static constexpr PixelFormatEnum value =
      ChannelTypeID<P>::value != VW_CHANNEL_UNKNOWN ? VW_PIXEL_SCALAR : VW_PIXEL_UNKNOWN;
};
template <class T> struct PixelFormatID<PixelGray<T>> { static constexpr PixelFormatEnum value = VW_PIXEL_GRAY; };
template <class T> struct PixelFormatID<PixelGrayA<T>> { static constexpr PixelFormatEnum value = VW_PIXEL_GRAYA; };
template <class T> struct PixelFormatID<PixelRGB<T>> { static constexpr PixelFormatEnum value = VW_PIXEL_RGB; };
template <class T> struct PixelFormatID<PixelRGBA<T>> { static constexpr PixelFormatEnum value = VW_PIXEL_RGBA; };
template <class T> struct PixelFormatID<PixelHSV<T>> { static constexpr PixelFormatEnum value = VW_PIXEL_HSV; };
template <class T> struct PixelFormatID<PixelXYZ<T>> { static constexpr PixelFormatEnum value = VW_PIXEL_XYZ; };
template <class P> inline constexpr PixelFormatEnum PixelFormatID_v = PixelFormatID<P>::value;

} // namespace vw

#endif // VW_FILEIO_PIXELFORMAT_H
