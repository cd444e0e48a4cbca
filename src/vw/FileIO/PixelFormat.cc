// Sizes and names of the run-time pixel formats and channel types.
#include <vw/FileIO/PixelFormat.h>

namespace vw {

std::size_t channel_size(ChannelTypeEnum type) {
  switch (type) {
    case VW_CHANNEL_INT8: case VW_CHANNEL_UINT8: return 1;
    case VW_CHANNEL_INT16: case VW_CHANNEL_UINT16: return 2;
    case VW_CHANNEL_INT32: case VW_CHANNEL_UINT32: case VW_CHANNEL_FLOAT32: return 4;
    case VW_CHANNEL_INT64: case VW_CHANNEL_UINT64: case VW_CHANNEL_FLOAT64: return 8;
    default: return 0;
  }
}

int32 num_channels(PixelFormatEnum format) {
  switch (format) {
    case VW_PIXEL_SCALAR: case VW_PIXEL_GRAY: return 1;
    case VW_PIXEL_GRAYA: return 2;
    case VW_PIXEL_RGB: case VW_PIXEL_HSV: case VW_PIXEL_XYZ: return 3;
    case VW_PIXEL_RGBA: return 4;
    default: return 0;
  }
}

char const* channel_type_name(ChannelTypeEnum type) {
  switch (type) {
    case VW_CHANNEL_INT8: return "INT8";
    case VW_CHANNEL_UINT8: return "UINT8";
    case VW_CHANNEL_INT16: return "INT16";
    case VW_CHANNEL_UINT16: return "UINT16";
    case VW_CHANNEL_INT32: return "INT32";
    case VW_CHANNEL_UINT32: return "UINT32";
    case VW_CHANNEL_INT64: return "INT64";
    case VW_CHANNEL_UINT64: return "UINT64";
    case VW_CHANNEL_FLOAT32: return "FLOAT32";
    case VW_CHANNEL_FLOAT64: return "FLOAT64";
    default: return "UNKNOWN";
  }
}

char const* pixel_format_name(PixelFormatEnum format) {
  switch (format) {
    case VW_PIXEL_SCALAR: return "SCALAR";
    case VW_PIXEL_GRAY: return "GRAY";
    case VW_PIXEL_GRAYA: return "GRAYA";
    case VW_PIXEL_RGB: return "RGB";
    case VW_PIXEL_RGBA: return "RGBA";
    case VW_PIXEL_HSV: return "HSV";
    case VW_PIXEL_XYZ: return "XYZ";
    default: return "UNKNOWN";
  }
}

bool channel_type_is_float(ChannelTypeEnum type) {
  return type == VW_CHANNEL_FLOAT32 || type == VW_CHANNEL_FLOAT64;
}

bool pixel_format_has_alpha(PixelFormatEnum format) {
  return format == VW_PIXEL_GRAYA || format == VW_PIXEL_RGBA;
}

} // namespace vw
