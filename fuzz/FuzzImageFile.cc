// Fuzz target of an image file driver: any bytes, as a file of the extension
// VW_FUZZ_EXTENSION (".png", ".exr", ".img": set per target in fuzz/<format>.cmake), opened through
// DiskImageResource::open from memory (FuzzInputFile.h: no temporary file) and read
// whole, either decode or give a vw::Exception; anything else (a crash, another exception, a
// sanitizer report) is a finding. Images over 4096x4096
// are only opened, not read. The decoded pixels then go through the masked, multi-channel
// and nodata paths (FuzzReadPaths.h).
#include <vw/FileIO/DiskImageResource.h>
#include <vw/Core/Exception.h>

#include "FuzzInputFile.h"
#include "FuzzReadPaths.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>


extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    auto res = vw::fuzz::open_input(data, size, VW_FUZZ_EXTENSION);
    if (res->cols() <= 0 || res->rows() <= 0 || res->planes() <= 0) std::abort();
    if (res->cols() > 4096 || res->rows() > 4096 ||
        int64_t(res->cols()) * res->rows() > int64_t(4096) * 4096)
      return 0;
    vw::ImageFormat f = res->format();
    std::size_t const bytes = std::size_t(f.cols) * std::size_t(f.rows) * std::size_t(f.planes) *
                              vw::channel_size(f.channel_type) *
                              std::size_t(vw::num_channels(f.pixel_format));
    std::vector<unsigned char> pixels(bytes);
    vw::ImageBuffer const raw = vw::ImageBuffer::contiguous(pixels.data(), f);
    vw::BBox2i const whole(0, 0, f.cols, f.rows);
    res->read(raw, whole);
    uint8_t const flags = size > 0 ? data[size / 2] : 0;
    vw::fuzz::read_masked_paths(*res, raw, whole, flags, vw::fuzz::nodata_from(data, size));
  } catch (vw::Exception const&) {
  }
  return 0;
}
