// The TIFF resource (see DiskImageResourceTIFF.h): a thin front over tiff::Reader (reading,
// TIFFReader.cc) or tiff::Writer (writing, TIFFWriter.cc), and the helpers they share.
#include <vw/FileIO/DiskImageResourceTIFF.h>
#include <vw/FileIO/detail/TIFFDriver.h>
#include <vw/Core/Exception.h>

#define TIFF_DISABLE_DEPRECATED  // libtiff's int32 etc. would clash with vw's
#include <tiffio.h>

#include <cstdarg>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <mutex>
#include <memory>

namespace vw {
namespace tiff {
namespace {

int on_error(TIFF*, void* user_data, char const* module, char const* fmt, va_list ap) {
  auto* sink = static_cast<MessageSink*>(user_data);
  if (sink && sink->first_error.empty()) {
    char text[512];
    std::vsnprintf(text, sizeof text, fmt, ap);
    sink->first_error = (module && *module) ? std::string(module) + ": " + text : std::string(text);
  }
  return 1;  // handled: libtiff's global handler (stderr) is not called
}

int on_warning(TIFF*, void*, char const*, char const*, va_list) { return 1; }

// The tags libtiff does not define itself (it knows GDAL_NODATA in recent versions).
TIFFFieldInfo const geotiff_fields[] = {
    {33550, TIFF_VARIABLE, TIFF_VARIABLE, TIFF_DOUBLE, FIELD_CUSTOM, 1, 1, const_cast<char*>("ModelPixelScaleTag")},
    {33922, TIFF_VARIABLE, TIFF_VARIABLE, TIFF_DOUBLE, FIELD_CUSTOM, 1, 1, const_cast<char*>("ModelTiepointTag")},
    {34264, TIFF_VARIABLE, TIFF_VARIABLE, TIFF_DOUBLE, FIELD_CUSTOM, 1, 1, const_cast<char*>("ModelTransformationTag")},
    {34735, TIFF_VARIABLE, TIFF_VARIABLE, TIFF_SHORT, FIELD_CUSTOM, 1, 1, const_cast<char*>("GeoKeyDirectoryTag")},
    {34736, TIFF_VARIABLE, TIFF_VARIABLE, TIFF_DOUBLE, FIELD_CUSTOM, 1, 1, const_cast<char*>("GeoDoubleParamsTag")},
    {34737, TIFF_VARIABLE, TIFF_VARIABLE, TIFF_ASCII, FIELD_CUSTOM, 1, 0, const_cast<char*>("GeoAsciiParamsTag")},
    {TIFFTAG_GDAL_NODATA, TIFF_VARIABLE, TIFF_VARIABLE, TIFF_ASCII, FIELD_CUSTOM, 1, 0, const_cast<char*>("GDALNoDataValue")},
};

TIFFExtendProc g_parent_extender = nullptr;

void extend_tags(TIFF* tif) {
  for (TIFFFieldInfo const& f : geotiff_fields)
    if (!TIFFFindField(tif, f.field_tag, TIFF_ANY)) TIFFMergeFieldInfo(tif, &f, 1);
  if (g_parent_extender) g_parent_extender(tif);
}

} // namespace

void register_geotiff_tags() {
  static std::once_flag once;
  std::call_once(once, [] { g_parent_extender = TIFFSetTagExtender(&extend_tags); });
}

std::string geotiff_problem(GeoTIFFTags const& t) {
  if (t.model_tiepoint.size() % 6 != 0)
    return "ModelTiepointTag holds " + std::to_string(t.model_tiepoint.size()) + " values, not a multiple of 6";
  if (!t.model_pixel_scale.empty() && t.model_pixel_scale.size() != 3)
    return "ModelPixelScaleTag holds " + std::to_string(t.model_pixel_scale.size()) + " values, not 3";
  if (!t.model_transformation.empty() && t.model_transformation.size() != 16)
    return "ModelTransformationTag holds " + std::to_string(t.model_transformation.size()) + " values, not 16";
  auto const& k = t.geo_key_directory;
  if (k.empty()) return "";
  if (k.size() < 4) return "the GeoKey directory holds " + std::to_string(k.size()) + " values, less than its header";
  std::size_t const need = 4 + 4 * std::size_t(k[3]);
  if (k.size() < need)
    return "the GeoKey directory is truncated: " + std::to_string(k[3]) + " keys need " + std::to_string(need) +
           " values, it holds " + std::to_string(k.size());
  for (std::size_t i = 4; i < need; i += 4) {
    uint16 const where = k[i + 1], count = k[i + 2], offset = k[i + 3];
    std::size_t const size = where == 34736 ? t.geo_double_params.size()
                             : where == 34737 ? t.geo_ascii_params.size()
                             : where == 34735 ? k.size() : 0;
    if (where != 0 && std::size_t(offset) + count > size)
      return "GeoKey " + std::to_string(k[i]) + " points past the end of tag " + std::to_string(where);
  }
  return "";
}

namespace {
// libtiff's client I/O over a MemorySource: one cursor per handle, the bytes mapped as they are.
struct MemoryCursor {
  MemorySource const* source;
  uint64 pos = 0;
};
tmsize_t memory_read(thandle_t h, void* out, tmsize_t n) {
  auto* c = static_cast<MemoryCursor*>(h);
  uint64 const size = c->source->size();
  uint64 const k = c->pos >= size ? 0 : std::min<uint64>(uint64(n), size - c->pos);
  if (k) std::memcpy(out, c->source->data() + c->pos, std::size_t(k));
  c->pos += k;
  return tmsize_t(k);
}
tmsize_t memory_write(thandle_t, void*, tmsize_t) { return -1; }
toff_t memory_seek(thandle_t h, toff_t off, int whence) {
  auto* c = static_cast<MemoryCursor*>(h);
  uint64 const base = whence == SEEK_CUR ? c->pos : whence == SEEK_END ? c->source->size() : 0;
  c->pos = base + off;  // past the end is allowed, as for a file; reads there get nothing
  return toff_t(c->pos);
}
int memory_close(thandle_t h) {
  delete static_cast<MemoryCursor*>(h);
  return 0;
}
toff_t memory_size(thandle_t h) { return toff_t(static_cast<MemoryCursor*>(h)->source->size()); }
int memory_map(thandle_t h, void** base, toff_t* size) {
  auto* c = static_cast<MemoryCursor*>(h);
  *base = const_cast<unsigned char*>(c->source->data());
  *size = toff_t(c->source->size());
  return 1;
}
void memory_unmap(thandle_t, void*, toff_t) {}
} // namespace

/// The open options every TIFF open uses: the allocation cap and the messages into sink.
/// Null (with sink->first_error set) when libtiff cannot allocate them.
std::unique_ptr<TIFFOpenOptions, void (*)(TIFFOpenOptions*)> open_options(MessageSink* sink) {
  std::unique_ptr<TIFFOpenOptions, void (*)(TIFFOpenOptions*)> opts(TIFFOpenOptionsAlloc(), &TIFFOpenOptionsFree);
  if (!opts) {
    sink->first_error = "out of memory";
    return opts;
  }
  TIFFOpenOptionsSetMaxSingleMemAlloc(opts.get(), tmsize_t(DiskImageResourceTIFF::max_block_bytes));
  TIFFOpenOptionsSetErrorHandlerExtR(opts.get(), &on_error, sink);
  TIFFOpenOptionsSetWarningHandlerExtR(opts.get(), &on_warning, sink);
  return opts;
}

TIFF* open_tiff_memory(MemorySource const& source, char const* mode, MessageSink* sink) {
  auto const opts = open_options(sink);
  if (!opts) return nullptr;
  auto* cursor = new MemoryCursor{&source};
  // TIFFClose calls the close procedure (freeing the cursor); a failed open does not.
  TIFF* tif = TIFFClientOpenExt(source.name().c_str(), mode, cursor, memory_read, memory_write, memory_seek,
                                memory_close, memory_size, memory_map, memory_unmap, opts.get());
  if (!tif) delete cursor;
  return tif;
}

TIFF* open_tiff(std::string const& name, char const* mode, int fd, MessageSink* sink) {
  auto const opts = open_options(sink);
  if (!opts) return nullptr;
  return fd < 0 ? TIFFOpenExt(name.c_str(), mode, opts.get()) : TIFFFdOpenExt(fd, name.c_str(), mode, opts.get());
}

ImageBuffer crop(ImageBuffer const& b, int32 x, int32 y, int32 w, int32 h) {
  ImageBuffer out = b;
  out.data = static_cast<unsigned char*>(b.data) + x * b.cstride + y * b.rstride;
  out.format.cols = w;
  out.format.rows = h;
  return out;
}

void copy_pixels(ImageBuffer const& dst, ImageBuffer const& src, ConvertOptions const& conversion) {
  ImageFormat const& d = dst.format;
  ImageFormat const& s = src.format;
  std::ptrdiff_t const px = std::ptrdiff_t(channel_size(s.channel_type)) * num_channels(s.pixel_format);
  if (d.pixel_format != s.pixel_format || d.channel_type != s.channel_type || d.cols != s.cols ||
      d.rows != s.rows || d.planes != s.planes || px == 0 || dst.cstride != px || src.cstride != px) {
    convert(dst, src, conversion);
    return;
  }
  std::size_t const bytes = std::size_t(px) * std::size_t(s.cols);
  for (int32 p = 0; p < s.planes; ++p)
    for (int32 y = 0; y < s.rows; ++y)
      std::memcpy(static_cast<unsigned char*>(dst.data) + p * dst.pstride + y * dst.rstride,
                  static_cast<unsigned char const*>(src.data) + p * src.pstride + y * src.rstride,
                  bytes);
}

} // namespace tiff

DiskImageResourceTIFF::DiskImageResourceTIFF(std::string const& filename)
    : DriverResource(filename), m_reader(std::make_unique<tiff::Reader>(filename)) {
  m_format = m_reader->format();
  m_nodata_read = m_reader->nodata();
}

DiskImageResourceTIFF::DiskImageResourceTIFF(MemorySource const& source)
    : DriverResource(source.name()), m_reader(std::make_unique<tiff::Reader>(source)) {
  m_format = m_reader->format();
  m_nodata_read = m_reader->nodata();
}

DiskImageResourceTIFF::DiskImageResourceTIFF(std::string const& filename, ImageFormat const& format,
                                             ImageWriteOptions const& options)
    : DriverResource(filename), m_writer(std::make_unique<tiff::Writer>(filename, format, options)) {
  m_format = m_writer->format();
}

DiskImageResourceTIFF::~DiskImageResourceTIFF() = default;

Vector2i DiskImageResourceTIFF::native_block_size() const {
  return m_reader ? m_reader->preferred_read_size() : m_writer->block_size();
}

Vector2i DiskImageResourceTIFF::block_write_size() const {
  return m_writer ? m_writer->block_size() : Vector2i(cols(), rows());
}

bool DiskImageResourceTIFF::is_tiled() const {
  return m_reader ? m_reader->tiled() : m_writer->tiled();
}

void DiskImageResourceTIFF::read(ImageBuffer const& dst, BBox2i const& bbox) const {
  if (!m_reader)
    vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\" was opened for writing, not reading");
  m_reader->read(dst, bbox, read_conversion(dst));
}

void DiskImageResourceTIFF::write(ImageBuffer const& src, BBox2i const& bbox) {
  if (!m_writer)
    vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\" was opened for reading, not writing");
  m_writer->write(src, bbox, write_conversion(src));
}

bool DiskImageResourceTIFF::concurrent_writes() const { return m_writer && m_writer->concurrent(); }

void DiskImageResourceTIFF::flush() {
  if (m_writer) m_writer->flush();
}

void DiskImageResourceTIFF::set_bigtiff(bool force) {
  if (!m_writer)
    vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\": set_bigtiff on a file opened for reading");
  m_writer->set_bigtiff(force);
}

void DiskImageResourceTIFF::set_nodata_write(double value) {
  if (!m_writer)
    vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\": set_nodata_write on a file opened for reading");
  m_writer->set_nodata(value);
  DiskImageResource::set_nodata_write(value);
}

GeoTIFFTags const& DiskImageResourceTIFF::geotiff_tags() const {
  return m_reader ? m_reader->geotiff_tags() : m_writer->geotiff_tags();
}

void DiskImageResourceTIFF::set_geotiff_tags(GeoTIFFTags const& tags) {
  if (!m_writer)
    vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\": set_geotiff_tags on a file opened for reading");
  m_writer->set_geotiff_tags(tags);
}

} // namespace vw
