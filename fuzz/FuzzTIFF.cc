// Fuzz target of the TIFF driver: any bytes, read from memory (MemorySource), opened through
// DiskImageResource::open and read, either decode or give a vw::Exception; anything else (a
// crash, another exception, a sanitizer report) is a finding. Images of up to 16 MB are read
// whole and in native blocks; larger ones only in their first and last native blocks (when
// those are small), so lying headers still reach the decoders with bounded memory. The
// decoded pixels also go through the masked, multi-channel and nodata paths
// (FuzzReadPaths.h), and the file's GeoTIFF tags and nodata value are written into a new
// TIFF and must read back the same.
#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/DiskImageResourceTIFF.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Core/Exception.h>

#include "FuzzInputFile.h"
#include "FuzzReadPaths.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>


namespace {


constexpr std::size_t max_bytes = std::size_t(16) << 20;

uint8_t g_flags = 0;
double g_nodata = 0;

// Reads bbox into a buffer of the file's format, if that buffer is at most max_bytes, then
// through the other read paths.
void read_region(vw::DiskImageResource const& res, vw::BBox2i const& bbox) {
  vw::ImageFormat f = res.format();
  f.cols = bbox.width();
  f.rows = bbox.height();
  std::size_t const px = vw::channel_size(f.channel_type) * std::size_t(vw::num_channels(f.pixel_format));
  std::size_t const bytes = std::size_t(f.cols) * std::size_t(f.rows) * std::size_t(f.planes) * px;
  if (bytes == 0 || bytes > max_bytes) return;
  std::vector<unsigned char> pixels(bytes);
  vw::ImageBuffer const raw = vw::ImageBuffer::contiguous(pixels.data(), f);
  res.read(raw, bbox);
  vw::fuzz::read_masked_paths(res, raw, bbox, g_flags, g_nodata);
}

// The tags and nodata of res, written into a 1x1 TIFF, must read back the same.
void rewrite_tags(vw::DiskImageResource const& res) {
  auto const& tiff = dynamic_cast<vw::DiskImageResourceTIFF const&>(res);
  if (tiff.geotiff_tags().empty() && !res.has_nodata_read()) return;
  static std::string const name =
      (std::filesystem::temp_directory_path() / ("vw_fuzz_" + std::to_string(::getpid()) + "_tags.tif")).string();
  struct RemoveAtExit {
    ~RemoveAtExit() { std::remove(name.c_str()); }
  };
  static RemoveAtExit cleanup;
  vw::ImageFormat f;
  f.cols = f.rows = 1;
  f.pixel_format = vw::VW_PIXEL_GRAY;
  f.channel_type = vw::VW_CHANNEL_UINT8;
  {
    auto out = vw::DiskImageResource::create(name, f);
    auto& t = dynamic_cast<vw::DiskImageResourceTIFF&>(*out);
    t.set_geotiff_tags(tiff.geotiff_tags());
    if (res.has_nodata_read()) t.set_nodata_write(res.nodata_read());
    vw::ImageView<vw::uint8> one(1, 1);
    vw::write_image(*out, one);
  }
  auto back = vw::DiskImageResource::open(name);
  auto const& b = dynamic_cast<vw::DiskImageResourceTIFF const&>(*back);
  if (!(b.geotiff_tags() == tiff.geotiff_tags())) std::abort();
  if (back->has_nodata_read() != res.has_nodata_read()) std::abort();
  if (res.has_nodata_read()) {
    double const a = res.nodata_read(), c = back->nodata_read();
    if (!(a == c || (a != a && c != c))) std::abort();
  }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    g_flags = size > 0 ? data[size / 2] : 0;
    g_nodata = vw::fuzz::nodata_from(data, size);
    auto res = vw::fuzz::open_input(data, size, ".tif");
    rewrite_tags(*res);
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
