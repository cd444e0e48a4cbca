// Fuzz target of the TIFF driver: any bytes, saved as a .tif file, opened through
// DiskImageResource::open and read, either decode or give a vw::Exception; anything else (a
// crash, another exception, a sanitizer report) is a finding. Images of up to 16 MB are read
// whole and in native blocks; larger ones only in their first and last native blocks (when
// those are small), so lying headers still reach the decoders with bounded memory.
#include <vw/FileIO/DiskImageResource.h>
#include <vw/Core/Exception.h>

#include "FuzzInputFile.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>


namespace {


constexpr std::size_t max_bytes = std::size_t(16) << 20;

// Reads bbox into a buffer of the file's format, if that buffer is at most max_bytes.
void read_region(vw::DiskImageResource const& res, vw::BBox2i const& bbox) {
  vw::ImageFormat f = res.format();
  f.cols = bbox.width();
  f.rows = bbox.height();
  std::size_t const px = vw::channel_size(f.channel_type) * std::size_t(vw::num_channels(f.pixel_format));
  std::size_t const bytes = std::size_t(f.cols) * std::size_t(f.rows) * std::size_t(f.planes) * px;
  if (bytes == 0 || bytes > max_bytes) return;
  std::vector<unsigned char> pixels(bytes);
  res.read(vw::ImageBuffer::contiguous(pixels.data(), f), bbox);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string const& file = vw::fuzz::write_input_file(data, size, ".tif");
  try {
    auto res = vw::DiskImageResource::open(file);
    int32_t const cols = res->cols(), rows = res->rows();
    if (cols <= 0 || rows <= 0 || res->planes() <= 0) std::abort();
    vw::Vector2i const block = res->native_block_size();
    if (block(0) <= 0 || block(1) <= 0) std::abort();
    int32_t const bw = std::min(block(0), cols), bh = std::min(block(1), rows);
    read_region(*res, vw::BBox2i(0, 0, cols, rows));
    read_region(*res, vw::BBox2i(0, 0, bw, bh));
    read_region(*res, vw::BBox2i(cols - bw, rows - bh, bw, bh));
    read_region(*res, vw::BBox2i(cols / 3, rows / 2, std::max(1, cols / 3), 1));  // across blocks
  } catch (vw::Exception const&) {
  }
  return 0;
}
