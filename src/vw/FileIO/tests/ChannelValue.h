// channel_value: the FileIO tests' reading of one raw channel value, of any channel type, as
// a double, to compare pixels of any type with one expression.
#ifndef VW_FILEIO_TESTS_CHANNELVALUE_H
#define VW_FILEIO_TESTS_CHANNELVALUE_H

#include <vw/FileIO/PixelFormat.h>

#include <cstring>

/// The value of channel type t at p (unaligned); 0 for a type with no value.
inline double channel_value(void const* p, vw::ChannelTypeEnum t) {
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return double(v);
  };
  switch (t) {
    case vw::VW_CHANNEL_INT8: return get(vw::int8());
    case vw::VW_CHANNEL_UINT8: return get(vw::uint8());
    case vw::VW_CHANNEL_INT16: return get(vw::int16());
    case vw::VW_CHANNEL_UINT16: return get(vw::uint16());
    case vw::VW_CHANNEL_INT32: return get(vw::int32());
    case vw::VW_CHANNEL_UINT32: return get(vw::uint32());
    case vw::VW_CHANNEL_INT64: return get(vw::int64());
    case vw::VW_CHANNEL_UINT64: return get(vw::uint64());
    case vw::VW_CHANNEL_FLOAT32: return get(vw::float32());
    case vw::VW_CHANNEL_FLOAT64: return get(vw::float64());
    default: return 0;
  }
}

#endif // VW_FILEIO_TESTS_CHANNELVALUE_H
