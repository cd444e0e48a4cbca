// Writing TIFF files (tiff::Writer, TIFFDriver.h). The libtiff handle is opened at the first
// write() on a duplicate of the AtomicFileWriter temporary's descriptor (TIFFClose closes
// the duplicate; the writer still owns its file for commit()). Each block is encoded by its
// index as soon as it arrives, straight from the caller's memory when it already has the
// file's layout; flush() writes the directory and commits once every block is in.
#include <vw/FileIO/detail/TIFFDriver.h>
#include <vw/FileIO/detail/ScopeFail.h>
#include <vw/FileIO/DiskImageResourceTIFF.h>
#include <vw/Core/Exception.h>
#include <vw/Core/ScratchArena.h>

#define TIFF_DISABLE_DEPRECATED  // libtiff's int32 etc. would clash with vw's
#include <tiffio.h>

#include <unistd.h>
#include <libdeflate.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace vw::tiff {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

uint16 sample_format_of(ChannelTypeEnum t) {
  if (channel_type_is_float(t)) return SAMPLEFORMAT_IEEEFP;
  switch (t) {
    case VW_CHANNEL_INT8: case VW_CHANNEL_INT16: case VW_CHANNEL_INT32: case VW_CHANNEL_INT64:
      return SAMPLEFORMAT_INT;
    default: return SAMPLEFORMAT_UINT;
  }
}

// The GDAL_NODATA text of v, as GDAL writes it: integers as they are, else the shortest
// decimal that reads back as the same double ("nan" for NaN, "inf").
std::string nodata_text(double v) {
  char text[64];
  if (std::abs(v) < 1e15 && v == std::trunc(v)) {
    std::snprintf(text, sizeof text, "%.0f", v);
    return text;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) return text;
  }
  return text;  // NaN: "nan" at any precision
}

} // namespace

Writer::Writer(std::string filename, ImageFormat const& format, ImageWriteOptions const& options)
    : m_filename(std::move(filename)) {
  auto bad = [&](auto const&... what) {
    ArgumentErr e;
    e << "TIFF file \"" << m_filename << "\": ";
    (e << ... << what);
    vw_throw(e);
  };
  if (format.cols <= 0 || format.rows <= 0 ||
      uint64(format.cols) * uint64(format.rows) > DiskImageResourceTIFF::max_pixels)
    bad("cannot create a ", format.cols, "x", format.rows, " image");
  if (channel_size(format.channel_type) == 0) bad("unsupported channel type");
  m_format = format;
  switch (format.pixel_format) {
    case VW_PIXEL_SCALAR:
      if (format.planes < 1 || format.planes > DiskImageResourceTIFF::max_samples)
        bad("cannot hold ", format.planes, " planes");
      m_samples = uint16(format.planes);
      m_photometric = PHOTOMETRIC_MINISBLACK;
      m_extra.assign(m_samples - 1, EXTRASAMPLE_UNSPECIFIED);
      break;
    case VW_PIXEL_GRAY: m_samples = 1; m_photometric = PHOTOMETRIC_MINISBLACK; break;
    case VW_PIXEL_GRAYA:
      m_samples = 2;
      m_photometric = PHOTOMETRIC_MINISBLACK;
      m_extra = {EXTRASAMPLE_ASSOCALPHA};  // convert() premultiplies alpha
      break;
    case VW_PIXEL_RGB: case VW_PIXEL_HSV: case VW_PIXEL_XYZ:
      m_format.pixel_format = VW_PIXEL_RGB;
      m_samples = 3;
      m_photometric = PHOTOMETRIC_RGB;
      break;
    case VW_PIXEL_RGBA:
      m_samples = 4;
      m_photometric = PHOTOMETRIC_RGB;
      m_extra = {EXTRASAMPLE_ASSOCALPHA};
      break;
    default:
      if (!is_generic_pixel_format(format.pixel_format))
        bad("unsupported pixel format ", pixel_format_name(format.pixel_format));
      // Generic pixels (Vector<T,N>): N interleaved samples with no colour meaning.
      m_samples = uint16(num_channels(format.pixel_format));
      m_photometric = PHOTOMETRIC_MINISBLACK;
      m_extra.assign(m_samples - 1, EXTRASAMPLE_UNSPECIFIED);
  }
  if (m_format.pixel_format != VW_PIXEL_SCALAR && format.planes != 1)
    bad("cannot hold ", format.planes, " planes of ", pixel_format_name(format.pixel_format),
        " (use scalar pixels for multi-plane images)");
  m_separate = m_samples > 1 && m_format.pixel_format == VW_PIXEL_SCALAR;
  m_bits = uint16(8 * channel_size(format.channel_type));
  m_sample_format = sample_format_of(format.channel_type);

  std::string const name = lower(options.compression);
  if (name.empty() || name == "none") m_compression = COMPRESSION_NONE;
  else if (name == "lzw") m_compression = COMPRESSION_LZW;
  else if (name == "deflate" || name == "zip") m_compression = COMPRESSION_ADOBE_DEFLATE;
  else if (name == "packbits") m_compression = COMPRESSION_PACKBITS;
  else bad("unknown compression \"", options.compression, "\" (none, lzw, deflate, packbits)");
  if (options.compression_level < -1 || options.compression_level > 9)
    bad("compression level ", options.compression_level, " is not in 0..9");
  m_level = options.compression_level;
  if (m_compression == COMPRESSION_LZW || m_compression == COMPRESSION_ADOBE_DEFLATE)
    m_predictor = channel_type_is_float(format.channel_type) ? PREDICTOR_FLOATINGPOINT : PREDICTOR_HORIZONTAL;

  m_tiled = options.tiled;
  int32 const bw = options.block_size(0), bh = options.block_size(1);
  if (m_tiled) {
    if (bw <= 0 || bh <= 0 || bw % 16 != 0 || bh % 16 != 0)
      bad("tile size ", bw, "x", bh, " is not a positive multiple of 16");
    m_bw = uint32(bw);
    m_bh = uint32(bh);
  } else {
    if (bh <= 0) bad("strip height ", bh, " is not positive");
    m_bw = uint32(format.cols);
    m_bh = uint32(std::min(bh, format.rows));
  }
  std::size_t const sz = m_bits / 8;
  m_row_bytes = std::size_t(m_bw) * (m_separate ? 1 : m_samples) * sz;
  m_plane_bytes = m_row_bytes * m_bh;
  if (uint64(m_plane_bytes) * (m_separate ? m_samples : 1) > DiskImageResourceTIFF::max_block_bytes)
    bad("blocks of ", m_bw, "x", m_bh, " pixels are too large");
  m_across = uint32((uint64(format.cols) + m_bw - 1) / m_bw);
  m_down = uint32((uint64(format.rows) + m_bh - 1) / m_bh);
  m_written.assign(std::size_t(m_across) * m_down, false);
  m_remaining = m_written.size();
}

Writer::~Writer() {
  if (m_tif) TIFFClose(m_tif);  // the temporary is then removed by m_out, uncommitted
}

void Writer::check_not_started(char const* what) const {
  if (m_tif || m_failed || m_committed)
    vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\": " << what << " after the first write");
}

void Writer::set_nodata(double value) {
  check_not_started("set_nodata_write");
  m_nodata = value;
}

void Writer::set_geotiff_tags(GeoTIFFTags const& tags) {
  check_not_started("set_geotiff_tags");
  std::string const problem = geotiff_problem(tags);
  if (!problem.empty()) vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\": bad GeoTIFF tags: " << problem);
  for (auto const* v : {&tags.model_tiepoint, &tags.model_pixel_scale, &tags.model_transformation, &tags.geo_double_params})
    if (v->size() > 0xffff) vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\": a GeoTIFF tag of " << v->size() << " values");
  if (tags.geo_key_directory.size() > 0xffff)
    vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\": a GeoKey directory of " << tags.geo_key_directory.size() << " values");
  m_geo = tags;
}

void Writer::set_bigtiff(bool force) {
  if (m_tif || m_failed || m_committed)
    vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\": set_bigtiff after the first write");
  m_force_bigtiff = force;
}

void Writer::fail(std::string const& reason) {
  m_failed = true;
  if (m_tif) TIFFClose(m_tif);
  m_tif = nullptr;
  if (m_out) m_out->fail(reason);  // removes the temporary and throws
  vw_throw(IOErr() << "Error writing TIFF file \"" << m_filename << "\": " << reason);
}

void Writer::open_file() {
  m_out = std::make_unique<AtomicFileWriter>(m_filename, "TIFF");
  int const fd = ::dup(::fileno(m_out->file()));
  if (fd < 0) fail(std::strerror(errno));
  // Classic TIFF offsets are 32-bit: leave room for compression that does not shrink and for
  // the directory and its offset tables.
  uint64 const data = uint64(m_format.cols) * uint64(m_format.rows) * m_samples * (m_bits / 8);
  uint64 const estimate = data + data / 64 + uint64(m_written.size()) * m_samples * 16 + (uint64(1) << 20);
  bool const big = m_force_bigtiff || estimate >= (uint64(1) << 32);
  register_geotiff_tags();
  m_tif = open_tiff(m_filename, big ? "w8" : "w", fd, m_sink.get());
  if (!m_tif) {
    ::close(fd);
    fail(m_sink->text("cannot start the file"));
  }
  bool ok = TIFFSetField(m_tif, TIFFTAG_IMAGEWIDTH, uint32(m_format.cols)) &&
            TIFFSetField(m_tif, TIFFTAG_IMAGELENGTH, uint32(m_format.rows)) &&
            TIFFSetField(m_tif, TIFFTAG_SAMPLESPERPIXEL, m_samples) &&
            TIFFSetField(m_tif, TIFFTAG_BITSPERSAMPLE, m_bits) &&
            TIFFSetField(m_tif, TIFFTAG_SAMPLEFORMAT, m_sample_format) &&
            TIFFSetField(m_tif, TIFFTAG_PLANARCONFIG, m_separate ? PLANARCONFIG_SEPARATE : PLANARCONFIG_CONTIG) &&
            TIFFSetField(m_tif, TIFFTAG_PHOTOMETRIC, m_photometric) &&
            TIFFSetField(m_tif, TIFFTAG_ORIENTATION, ORIENTATION_TOPLEFT) &&
            TIFFSetField(m_tif, TIFFTAG_SOFTWARE, "Vision Workbench") &&
            TIFFSetField(m_tif, TIFFTAG_COMPRESSION, m_compression);
  if (ok && !m_extra.empty())
    ok = TIFFSetField(m_tif, TIFFTAG_EXTRASAMPLES, uint16(m_extra.size()), m_extra.data());
  if (ok && m_predictor != PREDICTOR_NONE) ok = TIFFSetField(m_tif, TIFFTAG_PREDICTOR, m_predictor);
  if (ok && m_nodata) {
    ok = TIFFSetField(m_tif, TIFFTAG_GDAL_NODATA, nodata_text(*m_nodata).c_str());
  }
  auto doubles = [&](uint32 tag, std::vector<double> const& v) {
    return v.empty() || TIFFSetField(m_tif, tag, uint16(v.size()), v.data());
  };
  if (ok)
    ok = doubles(33550, m_geo.model_pixel_scale) && doubles(33922, m_geo.model_tiepoint) &&
         doubles(34264, m_geo.model_transformation) && doubles(34736, m_geo.geo_double_params) &&
         (m_geo.geo_key_directory.empty() ||
          TIFFSetField(m_tif, 34735, uint16(m_geo.geo_key_directory.size()), m_geo.geo_key_directory.data())) &&
         (m_geo.geo_ascii_params.empty() || TIFFSetField(m_tif, 34737, m_geo.geo_ascii_params.c_str()));
  if (ok && m_compression == COMPRESSION_ADOBE_DEFLATE && m_level >= 0)
    ok = TIFFSetField(m_tif, TIFFTAG_ZIPQUALITY, m_level);
  if (ok && m_tiled)
    ok = TIFFSetField(m_tif, TIFFTAG_TILEWIDTH, m_bw) && TIFFSetField(m_tif, TIFFTAG_TILELENGTH, m_bh);
  else if (ok)
    ok = TIFFSetField(m_tif, TIFFTAG_ROWSPERSTRIP, m_bh);
  if (!ok) fail(m_sink->text("cannot set the TIFF tags"));
}

void Writer::write(ImageBuffer const& src, BBox2i const& bbox, ConvertOptions const& conversion) {
  if (m_committed)
    vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\": write after the file was completed");
  if (m_failed)
    vw_throw(IOErr() << "Error writing TIFF file \"" << m_filename << "\": an earlier write failed");
  int32 const x0 = bbox.min()(0), y0 = bbox.min()(1), x1 = bbox.max()(0), y1 = bbox.max()(1);
  if (x0 < 0 || y0 < 0 || x1 > m_format.cols || y1 > m_format.rows || x1 <= x0 || y1 <= y0 ||
      x0 % int32(m_bw) != 0 || y0 % int32(m_bh) != 0 ||
      (x1 % int32(m_bw) != 0 && x1 != m_format.cols) || (y1 % int32(m_bh) != 0 && y1 != m_format.rows))
    vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\": write region (" << x0 << "," << y0
                           << ") " << bbox.width() << "x" << bbox.height()
                           << " is not made of whole blocks of " << m_bw << "x" << m_bh << " in the "
                           << m_format.cols << "x" << m_format.rows << " image");
  if (src.cols() != bbox.width() || src.rows() != bbox.height() || src.planes() != m_format.planes)
    vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\": source is " << src.cols() << "x"
                           << src.rows() << "x" << src.planes() << " for a " << bbox.width() << "x"
                           << bbox.height() << "x" << m_format.planes << " region");
  if (concurrent()) {
    {
      std::lock_guard lock(m_mutex);
      if (m_failed)
        vw_throw(IOErr() << "Error writing TIFF file \"" << m_filename << "\": an earlier write failed");
      if (!m_tif) open_file();
    }
    for (uint32 by = uint32(y0) / m_bh; by * m_bh < uint32(y1); ++by)
      for (uint32 bx = uint32(x0) / m_bw; bx * m_bw < uint32(x1); ++bx) compress_block(src, bbox, bx, by, conversion);
    return;
  }
  if (!m_tif) open_file();
  for (uint32 by = uint32(y0) / m_bh; by * m_bh < uint32(y1); ++by)
    for (uint32 bx = uint32(x0) / m_bw; bx * m_bw < uint32(x1); ++bx) write_block(src, bbox, bx, by, conversion);
}

bool Writer::concurrent() const {
  return m_compression == COMPRESSION_ADOBE_DEFLATE &&
         (m_predictor == PREDICTOR_NONE || m_predictor == PREDICTOR_HORIZONTAL);
}

namespace {

/// TIFF's horizontal predictor on one row of n values, spp interleaved samples per pixel:
/// each value minus the one a pixel before it (modulo 2^bits, as libtiff computes it).
template <class T> void difference_row(unsigned char* row, std::size_t n, std::size_t spp) {
  T* v = reinterpret_cast<T*>(row);
  for (std::size_t i = n; i-- > spp;) v[i] = T(v[i] - v[i - spp]);
}

/// The deflate of n bytes into out as a zlib stream (what TIFF's deflate compression holds),
/// by libdeflate: whole-buffer compression, about twice zlib's speed at the same level (libtiff
/// itself uses it when built with it, as Debian's is). One compressor per thread and level:
/// allocating one costs more than compressing a small block. It is a configured object kept
/// for the thread's life, not scratch memory, so it stays a thread_local here (the scratch
/// arena lends bytes, Core/ScratchArena.h). False only when out of memory.
bool deflate_block(unsigned char const* data, std::size_t n, int level, ScratchArray<unsigned char>& out,
                   std::size_t& size) {
  struct Compressor {
    libdeflate_compressor* c = nullptr;
    int level = -1;
    ~Compressor() { libdeflate_free_compressor(c); }
  };
  static thread_local Compressor z;
  if (!z.c || z.level != level) {
    libdeflate_free_compressor(z.c);
    z.c = libdeflate_alloc_compressor(level);
    z.level = level;
    if (!z.c) return false;
  }
  out.resize(libdeflate_zlib_compress_bound(z.c, n));
  size = libdeflate_zlib_compress(z.c, data, n, out.data(), out.size());
  return size > 0;  // the bound makes room for any input
}

} // namespace

void Writer::compress_block(ImageBuffer const& src, BBox2i const& bbox, uint32 bx, uint32 by,
                            ConvertOptions const& conversion) {
  int32 const bx0 = int32(bx * m_bw), by0 = int32(by * m_bh);
  int32 const cols = std::min(int32(m_bw), m_format.cols - bx0);
  int32 const rows = std::min(int32(m_bh), m_format.rows - by0);
  std::size_t const sz = m_bits / 8, tplanes = m_separate ? m_samples : 1;
  std::size_t const block_rows = m_tiled ? m_bh : uint32(rows), encoded = m_row_bytes * block_rows;
  // The block in the file's layout (edge tiles padded with zeros), its own copy: the
  // predictor works in place. Both buffers are scratch from the thread's arena.
  ScratchArray<unsigned char> raw(m_plane_bytes * tplanes), packed;
  if (cols != int32(m_bw) || std::size_t(rows) != block_rows) std::fill(raw.begin(), raw.end(), 0);
  ImageFormat f = m_format;
  f.cols = cols;
  f.rows = rows;
  ImageBuffer const block(raw.data(), f, std::ptrdiff_t((m_separate ? 1 : m_samples) * sz),
                          std::ptrdiff_t(m_row_bytes), m_separate ? std::ptrdiff_t(m_plane_bytes) : 0);
  copy_pixels(block, crop(src, bx0 - bbox.min()(0), by0 - bbox.min()(1), cols, rows), conversion);
  std::size_t const spp = m_separate ? 1 : m_samples, values = m_row_bytes / sz;
  for (std::size_t p = 0; p < tplanes; ++p) {
    unsigned char* plane = raw.data() + p * m_plane_bytes;
    if (m_predictor == PREDICTOR_HORIZONTAL)
      for (std::size_t r = 0; r < block_rows; ++r) {
        unsigned char* row = plane + r * m_row_bytes;
        switch (sz) {
          case 1: difference_row<uint8>(row, values, spp); break;
          case 2: difference_row<uint16>(row, values, spp); break;
          case 4: difference_row<uint32>(row, values, spp); break;
          default: difference_row<uint64>(row, values, spp); break;
        }
      }
    std::size_t size = 0;
    bool const compressed = deflate_block(plane, encoded, m_level < 0 ? 6 : m_level, packed, size);
    std::lock_guard lock(m_mutex);
    if (m_failed)
      vw_throw(IOErr() << "Error writing TIFF file \"" << m_filename << "\": an earlier write failed");
    if (!compressed) fail("out of memory compressing a block");
    uint32 const index = m_tiled ? TIFFComputeTile(m_tif, uint32(bx0), uint32(by0), 0, uint16(p))
                                 : TIFFComputeStrip(m_tif, uint32(by0), uint16(p));
    m_sink->clear();
    tmsize_t const n = m_tiled ? TIFFWriteRawTile(m_tif, index, packed.data(), tmsize_t(size))
                               : TIFFWriteRawStrip(m_tif, index, packed.data(), tmsize_t(size));
    if (n < 0) fail(m_sink->text("cannot write a block"));
  }
  std::lock_guard lock(m_mutex);
  mark_written(bx, by);
}

void Writer::mark_written(uint32 bx, uint32 by) {
  std::size_t const i = std::size_t(by) * m_across + bx;
  if (!m_written[i]) {
    m_written[i] = true;
    --m_remaining;
  }
}

void Writer::write_block(ImageBuffer const& src, BBox2i const& bbox, uint32 bx, uint32 by,
                         ConvertOptions const& conversion) {
  int32 const bx0 = int32(bx * m_bw), by0 = int32(by * m_bh);
  int32 const cols = std::min(int32(m_bw), m_format.cols - bx0);
  int32 const rows = std::min(int32(m_bh), m_format.rows - by0);
  std::size_t const sz = m_bits / 8;
  std::size_t const tplanes = m_separate ? m_samples : 1;
  std::size_t const encoded = m_row_bytes * (m_tiled ? m_bh : uint32(rows));
  ImageBuffer const part = crop(src, bx0 - bbox.min()(0), by0 - bbox.min()(1), cols, rows);
  bool const whole = !m_tiled || (cols == int32(m_bw) && rows == int32(m_bh));
  unsigned char* data = nullptr;
  if (whole && tplanes == 1 && src.format.pixel_format == m_format.pixel_format &&
      src.format.channel_type == m_format.channel_type &&
      src.cstride == std::ptrdiff_t(m_samples * sz) && src.rstride == std::ptrdiff_t(m_row_bytes)) {
    // The caller's rows are the block: libtiff encodes from them (with the native byte order
    // it writes, it does not modify them; the predictor works on a copy).
    data = static_cast<unsigned char*>(part.data);
  } else {
    if (m_buffer.size() < m_plane_bytes * tplanes) m_buffer.resize(m_plane_bytes * tplanes);
    if (!whole) std::memset(m_buffer.data(), 0, m_plane_bytes * tplanes);  // padding of edge tiles
    ImageFormat f = m_format;
    f.cols = cols;
    f.rows = rows;
    ImageBuffer const block(m_buffer.data(), f, std::ptrdiff_t((m_separate ? 1 : m_samples) * sz),
                            std::ptrdiff_t(m_row_bytes), m_separate ? std::ptrdiff_t(m_plane_bytes) : 0);
    copy_pixels(block, part, conversion);
    data = m_buffer.data();
  }
  for (std::size_t p = 0; p < tplanes; ++p) {
    uint32 const index = m_tiled ? TIFFComputeTile(m_tif, uint32(bx0), uint32(by0), 0, uint16(p))
                                 : TIFFComputeStrip(m_tif, uint32(by0), uint16(p));
    m_sink->clear();
    unsigned char* plane = data + p * m_plane_bytes;
    tmsize_t const n = m_tiled ? TIFFWriteEncodedTile(m_tif, index, plane, tmsize_t(encoded))
                               : TIFFWriteEncodedStrip(m_tif, index, plane, tmsize_t(encoded));
    if (n < 0) fail(m_sink->text("cannot encode a block"));
  }
  mark_written(bx, by);
}

void Writer::flush() {
  if (m_committed) return;
  if (m_failed)
    vw_throw(IOErr() << "Error writing TIFF file \"" << m_filename << "\": an earlier write failed");
  if (!m_tif || m_remaining > 0)
    vw_throw(IOErr() << "TIFF file \"" << m_filename << "\" is not complete: " << m_remaining << " of "
                     << m_written.size() << " blocks not written");
  m_sink->clear();
  if (!TIFFFlush(m_tif)) fail(m_sink->text("cannot write the directory"));
  TIFFClose(m_tif);
  m_tif = nullptr;
  detail::ScopeFail mark([&] { m_failed = true; });
  m_out->commit();
  m_committed = true;
}

} // namespace vw::tiff
