// convert() between run-time described image buffers.
#include <vw/FileIO/ImageBuffer.h>
#include <vw/Core/Exception.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace vw {

ImageBuffer ImageBuffer::contiguous(void* d, ImageFormat const& f) {
  std::ptrdiff_t const cs = std::ptrdiff_t(channel_size(f.channel_type)) * num_channels(f.pixel_format);
  return ImageBuffer(d, f, cs, cs * f.cols, cs * f.cols * f.rows);
}

namespace {

// Channel value at p as a double, as a fraction of its range when `unit`.
template <class T> double load_as(void const* p, bool unit) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if constexpr (std::is_floating_point_v<T>) return double(v);
  else return unit ? double(v) / double(std::numeric_limits<T>::max()) : double(v);
}

template <class T> void store_as(void* p, double v, bool unit) {
  T out;
  if constexpr (std::is_floating_point_v<T>) {
    out = static_cast<T>(v);
  } else {
    double w = unit ? v * double(std::numeric_limits<T>::max()) : v;
    if (!(w > double(std::numeric_limits<T>::lowest()))) out = std::numeric_limits<T>::lowest();
    else if (w >= double(std::numeric_limits<T>::max())) out = std::numeric_limits<T>::max();
    else out = static_cast<T>(w < 0 ? w - 0.5 : w + 0.5);
  }
  std::memcpy(p, &out, sizeof(T));
}

using LoadFn = double (*)(void const*, bool);
using StoreFn = void (*)(void*, double, bool);

LoadFn loader(ChannelTypeEnum t) {
  switch (t) {
    case VW_CHANNEL_INT8: return &load_as<int8>;
    case VW_CHANNEL_UINT8: return &load_as<uint8>;
    case VW_CHANNEL_INT16: return &load_as<int16>;
    case VW_CHANNEL_UINT16: return &load_as<uint16>;
    case VW_CHANNEL_INT32: return &load_as<int32>;
    case VW_CHANNEL_UINT32: return &load_as<uint32>;
    case VW_CHANNEL_INT64: return &load_as<int64>;
    case VW_CHANNEL_UINT64: return &load_as<uint64>;
    case VW_CHANNEL_FLOAT32: return &load_as<float32>;
    case VW_CHANNEL_FLOAT64: return &load_as<float64>;
    default: return nullptr;
  }
}

StoreFn storer(ChannelTypeEnum t) {
  switch (t) {
    case VW_CHANNEL_INT8: return &store_as<int8>;
    case VW_CHANNEL_UINT8: return &store_as<uint8>;
    case VW_CHANNEL_INT16: return &store_as<int16>;
    case VW_CHANNEL_UINT16: return &store_as<uint16>;
    case VW_CHANNEL_INT32: return &store_as<int32>;
    case VW_CHANNEL_UINT32: return &store_as<uint32>;
    case VW_CHANNEL_INT64: return &store_as<int64>;
    case VW_CHANNEL_UINT64: return &store_as<uint64>;
    case VW_CHANNEL_FLOAT32: return &store_as<float32>;
    case VW_CHANNEL_FLOAT64: return &store_as<float64>;
    default: return nullptr;
  }
}

bool is_color(PixelFormatEnum f) {
  return f == VW_PIXEL_SCALAR || f == VW_PIXEL_GRAY || f == VW_PIXEL_GRAYA || f == VW_PIXEL_RGB ||
         f == VW_PIXEL_RGBA;
}

// The opaque alpha of a channel type, in the units load/store use.
double opaque(ChannelTypeEnum t, bool unit) {
  if (unit || channel_type_is_float(t)) return 1.0;
  switch (t) {
    case VW_CHANNEL_INT8: return double(std::numeric_limits<int8>::max());
    case VW_CHANNEL_UINT8: return double(std::numeric_limits<uint8>::max());
    case VW_CHANNEL_INT16: return double(std::numeric_limits<int16>::max());
    case VW_CHANNEL_UINT16: return double(std::numeric_limits<uint16>::max());
    case VW_CHANNEL_INT32: return double(std::numeric_limits<int32>::max());
    case VW_CHANNEL_UINT32: return double(std::numeric_limits<uint32>::max());
    case VW_CHANNEL_INT64: return double(std::numeric_limits<int64>::max());
    case VW_CHANNEL_UINT64: return double(std::numeric_limits<uint64>::max());
    default: return 1.0;
  }
}

} // namespace

void convert(ImageBuffer const& dst, ImageBuffer const& src, bool rescale) {
  ImageFormat const& df = dst.format;
  ImageFormat const& sf = src.format;
  if (df.cols != sf.cols || df.rows != sf.rows || df.planes != sf.planes)
    vw_throw(ArgumentErr() << "convert: destination is " << df.cols << "x" << df.rows << "x"
                           << df.planes << " but source is " << sf.cols << "x" << sf.rows
                           << "x" << sf.planes);
  LoadFn const load = loader(sf.channel_type);
  StoreFn const store = storer(df.channel_type);
  if (!load || !store)
    vw_throw(ArgumentErr() << "convert: unsupported channel type " << channel_type_name(sf.channel_type)
                           << " -> " << channel_type_name(df.channel_type));
  bool const same_format = df.pixel_format == sf.pixel_format;
  if (!same_format && !(is_color(df.pixel_format) && is_color(sf.pixel_format)))
    vw_throw(ArgumentErr() << "convert: no conversion from pixel format "
                           << pixel_format_name(sf.pixel_format) << " to "
                           << pixel_format_name(df.pixel_format));
  int32 const snc = num_channels(sf.pixel_format), dnc = num_channels(df.pixel_format);
  std::size_t const ssz = channel_size(sf.channel_type), dsz = channel_size(df.channel_type);
  auto const* sbase = static_cast<unsigned char const*>(src.data);
  auto* dbase = static_cast<unsigned char*>(dst.data);

  if (same_format && sf.channel_type == df.channel_type) {  // plain copy
    std::size_t const bytes = ssz * std::size_t(snc);
    for (int32 p = 0; p < sf.planes; ++p)
      for (int32 y = 0; y < sf.rows; ++y) {
        auto const* s = sbase + p * src.pstride + y * src.rstride;
        auto* d = dbase + p * dst.pstride + y * dst.rstride;
        for (int32 x = 0; x < sf.cols; ++x) std::memcpy(d + x * dst.cstride, s + x * src.cstride, bytes);
      }
    return;
  }

  // Mixed channel types are always computed in units of the range when rescaling; without
  // rescaling, values keep their numeric meaning (opaque alpha is the type's maximum).
  bool const unit = rescale;
  double const d_opaque = opaque(df.channel_type, unit);
  bool const s_alpha = pixel_format_has_alpha(sf.pixel_format);
  bool const d_alpha = pixel_format_has_alpha(df.pixel_format);
  bool const s_rgb = sf.pixel_format == VW_PIXEL_RGB || sf.pixel_format == VW_PIXEL_RGBA;
  bool const d_rgb = df.pixel_format == VW_PIXEL_RGB || df.pixel_format == VW_PIXEL_RGBA;

  for (int32 p = 0; p < sf.planes; ++p)
    for (int32 y = 0; y < sf.rows; ++y) {
      auto const* srow = sbase + p * src.pstride + y * src.rstride;
      auto* drow = dbase + p * dst.pstride + y * dst.rstride;
      for (int32 x = 0; x < sf.cols; ++x) {
        auto const* s = srow + x * src.cstride;
        auto* d = drow + x * dst.cstride;
        double v[4];
        for (int32 c = 0; c < snc; ++c) v[c] = load(s + c * ssz, unit);
        if (same_format) {
          for (int32 c = 0; c < dnc; ++c) store(d + c * dsz, v[c], unit);
          continue;
        }
        double const a = s_alpha ? v[snc - 1] : d_opaque;
        double out[4];
        if (d_rgb) {
          if (s_rgb) { out[0] = v[0]; out[1] = v[1]; out[2] = v[2]; }
          else { out[0] = out[1] = out[2] = v[0]; }
          if (d_alpha) out[3] = a;
        } else {
          out[0] = s_rgb ? 0.299 * v[0] + 0.587 * v[1] + 0.114 * v[2] : v[0];
          if (d_alpha) out[1] = a;
        }
        for (int32 c = 0; c < dnc; ++c) store(d + c * dsz, out[c], unit);
      }
    }
}

} // namespace vw
