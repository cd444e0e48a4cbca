// For the fuzz targets of file drivers: the read paths beyond a plain read of the file's
// own format, over a region already decoded into `raw`: a read into masked pixels (the
// file's format, or N-channel generic pixels for a file of N planes) with and without
// rescaling, the nodata mask over the decoded pixels (the file's value, or one taken from
// the input), and writing masked pixels back with nodata fill. Anything but a vw::Exception
// is a finding; so is a mask that disagrees with the nodata rule.
#ifndef VW_FUZZ_FUZZREADPATHS_H
#define VW_FUZZ_FUZZREADPATHS_H

#include <vw/FileIO/DiskImageResource.h>
#include <vw/Core/Exception.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace vw::fuzz {

inline std::size_t buffer_bytes(ImageFormat const& f) {
  return std::size_t(f.cols) * std::size_t(f.rows) * std::size_t(f.planes) * channel_size(f.channel_type) *
         std::size_t(num_channels(f.pixel_format));
}

/// flags: bit 0 rescale, bit 1 float32 channels in memory; nodata_bits: a nodata value to
/// use when the file has none.
inline void read_masked_paths(DiskImageResource const& res, ImageBuffer const& raw, BBox2i const& bbox,
                              uint8_t flags, double input_nodata) {
  ImageFormat const& f = raw.format;
  ImageFormat m = f;
  if (f.pixel_format == VW_PIXEL_SCALAR && f.planes > 1) {
    if (f.planes > max_generic_channels) return;
    m.pixel_format = masked_pixel_format(generic_pixel_format(f.planes));
    m.planes = 1;
  } else {
    m.pixel_format = masked_pixel_format(f.pixel_format);
  }
  if (flags & 2) m.channel_type = VW_CHANNEL_FLOAT32;
  std::size_t const bytes = buffer_bytes(m);
  if (bytes == 0 || bytes > (std::size_t(16) << 20)) return;
  bool const rescale = flags & 1;
  std::vector<unsigned char> masked(bytes);
  ImageBuffer dst = ImageBuffer::contiguous(masked.data(), m);
  dst.rescale = rescale;
  read_resource(dst, res, bbox);

  // The nodata rule, checked on single-channel files: a pixel is invalid iff it is nodata.
  double const nodata = res.has_nodata_read() ? res.nodata_read() : input_nodata;
  ConvertOptions read{rescale, nodata, {}};
  convert(dst, raw, read);
  if (num_channels(f.pixel_format) == 1 && f.planes == 1 && channel_size(m.channel_type) == 4 &&
      m.channel_type == VW_CHANNEL_FLOAT32) {
    // The file's values as doubles, converted in one call (a call per pixel made tall
    // images of a few hundred bytes take seconds under the sanitizers).
    ImageFormat d = f;
    d.channel_type = VW_CHANNEL_FLOAT64;
    std::vector<double> values(std::size_t(f.cols) * std::size_t(f.rows));
    convert(ImageBuffer::contiguous(values.data(), d), raw, false);
    for (int32 y = 0; y < f.rows; ++y)
      for (int32 x = 0; x < f.cols; ++x) {
        float valid;
        std::memcpy(&valid, masked.data() + (std::size_t(y) * f.cols + x) * 8 + 4, 4);
        double const v = values[std::size_t(y) * std::size_t(f.cols) + std::size_t(x)];
        bool const is_nodata = v == nodata || (std::isnan(v) && std::isnan(nodata));
        if ((valid != 0) == is_nodata) std::abort();
      }
  }
  // And back into the file's format, invalid pixels filled with nodata.
  std::vector<unsigned char> back(buffer_bytes(f));
  convert(ImageBuffer::contiguous(back.data(), f), dst, ConvertOptions{rescale, {}, nodata});
}

/// A nodata value from the input's last 8 bytes (0 for shorter inputs): any double, NaN
/// and infinities included.
inline double nodata_from(uint8_t const* data, std::size_t size) {
  double v = 0;
  if (size >= 8) std::memcpy(&v, data + size - 8, 8);
  return v;
}

} // namespace vw::fuzz

#endif // VW_FUZZ_FUZZREADPATHS_H
