// Reading TIFF files (tiff::Reader, TIFFDriver.h). The first handle reads the directory and
// checks every size the header claims before anything is allocated for it; read() leases a
// handle from a small pool (opening another while all are busy, up to a few) and decodes the
// strips/tiles meeting the region, straight into the caller's buffer when it already has
// the file's layout, otherwise into the handle's reusable buffers and then converted.
#include <vw/FileIO/detail/TIFFDriver.h>
#include <vw/FileIO/detail/ClaimedSize.h>
#include <vw/FileIO/detail/ScopeFail.h>
#include <vw/FileIO/DiskImageResourceTIFF.h>
#include <vw/Core/Exception.h>

#define TIFF_DISABLE_DEPRECATED  // libtiff's int32 etc. would clash with vw's
#include <tiffio.h>

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <thread>

namespace vw::tiff {

struct Reader::Handle {
  TIFF* tif = nullptr;
  MessageSink sink;
  std::vector<unsigned char> raw, work, work2;  // reused across blocks
  ~Handle() {
    if (tif) TIFFClose(tif);
  }
};

// A handle borrowed from the pool; one that saw an error is closed rather than returned.
class Reader::Lease {
public:
  explicit Lease(Reader const& r) : m_reader(r) {
    std::unique_lock lock(r.m_mutex);
    for (;;) {
      if (!r.m_idle.empty()) {
        m_handle = std::move(r.m_idle.back());
        r.m_idle.pop_back();
        return;
      }
      if (r.m_open < r.m_max_handles) break;
      r.m_idle_cv.wait(lock);
    }
    ++r.m_open;
    lock.unlock();
    detail::ScopeFail undo([&] {
      lock.lock();
      --r.m_open;
      r.m_idle_cv.notify_one();
    });
    m_handle = r.open_handle();
  }
  ~Lease() {
    std::lock_guard lock(m_reader.m_mutex);
    if (m_ok) m_reader.m_idle.push_back(std::move(m_handle));
    else --m_reader.m_open;
    m_reader.m_idle_cv.notify_one();
  }
  Lease(Lease const&) = delete;
  Lease& operator=(Lease const&) = delete;
  Handle& operator*() const { return *m_handle; }
  void done() { m_ok = true; }

private:
  Reader const& m_reader;
  std::unique_ptr<Handle> m_handle;
  bool m_ok = false;
};

namespace {

uint64 ceil_div(uint64 a, uint64 b) { return (a + b - 1) / b; }

ChannelTypeEnum channel_type_of(uint16 bits, uint16 format) {
  if (format == SAMPLEFORMAT_IEEEFP) {
    if (bits == 32) return VW_CHANNEL_FLOAT32;
    if (bits == 64) return VW_CHANNEL_FLOAT64;
    return VW_CHANNEL_UNKNOWN;
  }
  bool const is_signed = format == SAMPLEFORMAT_INT;
  if (format != SAMPLEFORMAT_UINT && format != SAMPLEFORMAT_INT && format != SAMPLEFORMAT_VOID)
    return VW_CHANNEL_UNKNOWN;
  switch (bits) {
    case 8: return is_signed ? VW_CHANNEL_INT8 : VW_CHANNEL_UINT8;
    case 16: return is_signed ? VW_CHANNEL_INT16 : VW_CHANNEL_UINT16;
    case 32: return is_signed ? VW_CHANNEL_INT32 : VW_CHANNEL_UINT32;
    case 64: return is_signed ? VW_CHANNEL_INT64 : VW_CHANNEL_UINT64;
    default: return VW_CHANNEL_UNKNOWN;
  }
}

// Unpacks n samples of `bits` (1, 2 or 4; first sample in the high bits) into bytes,
// scaled to 0..255 when `scale` (gray), raw otherwise (palette indices).
void unpack_bits(unsigned char const* in, unsigned char* out, std::size_t n, int bits, bool scale) {
  int const per_byte = 8 / bits;
  unsigned const mask = (1u << bits) - 1;
  unsigned const factor = scale ? 255u / mask : 1u;
  for (std::size_t i = 0; i < n; ++i) {
    int const shift = 8 - bits * int(i % per_byte + 1);
    out[i] = static_cast<unsigned char>(((in[i / per_byte] >> shift) & mask) * factor);
  }
}

// Gathers `n` planes of size-`Size` samples (plane s at in + s * pstride) into pixels.
template <std::size_t Size>
void interleave_row(unsigned char const* in, std::size_t pstride, unsigned char* out, std::size_t cols,
                    std::size_t n) {
  for (std::size_t s = 0; s < n; ++s) {
    unsigned char const* src = in + s * pstride;
    unsigned char* dst = out + s * Size;
    for (std::size_t x = 0; x < cols; ++x) std::memcpy(dst + x * n * Size, src + x * Size, Size);
  }
}

// The values of tag as libtiff holds them (false when absent): a pointer and a count, for
// fields with and without a passed count.
bool get_values(TIFF* tif, uint32 tag, void const** data, uint32* count) {
  TIFFField const* f = TIFFFindField(tif, tag, TIFF_ANY);
  if (!f) return false;
  void* p = nullptr;
  if (TIFFFieldPassCount(f)) {
    if (TIFFFieldReadCount(f) == TIFF_VARIABLE2) {
      uint32 n = 0;
      if (!TIFFGetField(tif, tag, &n, &p)) return false;
      *count = n;
    } else {
      uint16 n = 0;
      if (!TIFFGetField(tif, tag, &n, &p)) return false;
      *count = n;
    }
  } else {
    if (!TIFFGetField(tif, tag, &p)) return false;
    *count = TIFFFieldDataType(f) == TIFF_ASCII && p ? uint32(std::strlen(static_cast<char const*>(p)))
                                                     : uint32(std::max(0, TIFFFieldReadCount(f)));
  }
  *data = p;
  return p != nullptr || *count == 0;
}

} // namespace

void Reader::read_tags(TIFF* tif) {
  void const* data = nullptr;
  uint32 n = 0;
  auto ascii = [&](uint32 tag, std::string& out) {
    if (!get_values(tif, tag, &data, &n)) return false;
    if (TIFFFieldDataType(TIFFFindField(tif, tag, TIFF_ANY)) != TIFF_ASCII)
      fail("tag " + std::to_string(tag) + " is not ASCII");
    out.assign(static_cast<char const*>(data), n);
    while (!out.empty() && out.back() == '\0') out.pop_back();
    return true;
  };
  auto doubles = [&](uint32 tag, std::vector<double>& out) {
    if (!get_values(tif, tag, &data, &n)) return;
    if (TIFFFieldDataType(TIFFFindField(tif, tag, TIFF_ANY)) != TIFF_DOUBLE)
      fail("tag " + std::to_string(tag) + " does not hold doubles");
    auto const* v = static_cast<double const*>(data);
    out.assign(v, v + n);
  };
  std::string nodata;
  if (ascii(TIFFTAG_GDAL_NODATA, nodata) && nodata.find_first_not_of(' ') != std::string::npos) {
    char const* b = nodata.c_str();
    while (*b == ' ') ++b;
    char* end = nullptr;
    double const v = std::strtod(b, &end);
    while (end && *end == ' ') ++end;
    if (end == b || !end || *end != '\0')
      fail("the GDAL_NODATA tag \"" + nodata.substr(0, 64) + "\" is not a number");
    m_nodata = v;
  }
  doubles(33550, m_geo.model_pixel_scale);
  doubles(33922, m_geo.model_tiepoint);
  doubles(34264, m_geo.model_transformation);
  doubles(34736, m_geo.geo_double_params);
  if (get_values(tif, 34735, &data, &n)) {
    if (TIFFFieldDataType(TIFFFindField(tif, 34735, TIFF_ANY)) != TIFF_SHORT) fail("the GeoKey directory is not SHORT");
    auto const* v = static_cast<uint16 const*>(data);
    m_geo.geo_key_directory.assign(v, v + n);
  }
  ascii(34737, m_geo.geo_ascii_params);
  std::string const problem = geotiff_problem(m_geo);
  if (!problem.empty()) fail("bad GeoTIFF tags: " + problem);
}

Reader::Reader(std::string filename) : m_filename(std::move(filename)) {
  unsigned const hw = std::thread::hardware_concurrency();
  m_max_handles = int(std::clamp(hw, 2u, 8u));
  struct stat st;
  if (::stat(m_filename.c_str(), &st) != 0)
    vw_throw(IOErr() << "Unable to open TIFF file \"" << m_filename << "\": " << std::strerror(errno));
  if (!S_ISREG(st.st_mode)) vw_throw(IOErr() << "TIFF file \"" << m_filename << "\" is not a regular file");
  m_file_size = uint64(st.st_size);
  open_first();
}

Reader::Reader(MemorySource const& source) : m_filename(source.name()), m_memory(source) {
  unsigned const hw = std::thread::hardware_concurrency();
  m_max_handles = int(std::clamp(hw, 2u, 8u));
  m_file_size = source.size();
  open_first();
}

TIFF* Reader::open(MessageSink* sink) const {
  return m_memory ? open_tiff_memory(*m_memory, "rm", sink) : open_tiff(m_filename, "rm", -1, sink);
}

void Reader::open_first() {
  register_geotiff_tags();
  auto first = std::make_unique<Handle>();
  first->tif = open(&first->sink);
  if (!first->tif) fail(first->sink.text("not a TIFF file"));
  inspect(first->tif);
  m_idle.push_back(std::move(first));  // kept for the first read
  m_open = 1;
}

Reader::~Reader() = default;

void Reader::fail(std::string const& reason) const {
  vw_throw(IOErr() << "Error reading TIFF file \"" << m_filename << "\": " << reason);
}

std::unique_ptr<Reader::Handle> Reader::open_handle() const {
  auto h = std::make_unique<Handle>();
  h->tif = open(&h->sink);
  if (!h->tif) fail(h->sink.text("cannot open"));
  uint32 w = 0, l = 0;
  TIFFGetField(h->tif, TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(h->tif, TIFFTAG_IMAGELENGTH, &l);
  if (w != m_width || l != m_height) fail("the file changed while open");
  if (m_jpeg_rgb && !TIFFSetField(h->tif, TIFFTAG_JPEGCOLORMODE, JPEGCOLORMODE_RGB))
    fail(h->sink.text("cannot convert JPEG YCbCr to RGB"));
  return h;
}

void Reader::inspect(TIFF* tif) {
  if (!TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &m_width) || !TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &m_height))
    fail("missing image width or length");
  uint16 sample_format = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG, photometric = 0;
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &m_samples);
  TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &m_bits);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &sample_format);
  TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &planar);
  TIFFGetFieldDefaulted(tif, TIFFTAG_COMPRESSION, &m_compression);
  if (!TIFFGetField(tif, TIFFTAG_PHOTOMETRIC, &photometric))
    photometric = m_samples >= 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK;
  uint16 extra_count = 0;
  uint16* extra_types = nullptr;
  bool const has_extra = TIFFGetField(tif, TIFFTAG_EXTRASAMPLES, &extra_count, &extra_types) && extra_count > 0;
  if (m_samples == 0 || m_samples > DiskImageResourceTIFF::max_samples)
    fail(std::to_string(m_samples) + " samples per pixel (limit " +
         std::to_string(DiskImageResourceTIFF::max_samples) + ")");
  if (!TIFFIsCODECConfigured(m_compression))
    fail("compression " + std::to_string(m_compression) + " is not supported by libtiff here");
  // Not against the file's size: compressed blocks may hold any number of pixels, and even
  // uncompressed files may be sparse (GDAL's blocks never written); each block's offset and
  // size are checked against the file when it is read.
  std::string const problem = detail::claimed_size_problem(m_width, m_height, DiskImageResourceTIFF::max_pixels);
  if (!problem.empty()) fail(problem);
  m_separate = planar == PLANARCONFIG_SEPARATE && m_samples > 1;

  if (photometric == PHOTOMETRIC_YCBCR) {
    if (m_compression != COMPRESSION_JPEG || m_samples != 3 || m_separate)
      fail("YCbCr data is supported only JPEG-compressed with 3 interleaved samples");
    if (!TIFFSetField(tif, TIFFTAG_JPEGCOLORMODE, JPEGCOLORMODE_RGB))
      fail("cannot convert JPEG YCbCr to RGB");
    m_jpeg_rgb = true;
    photometric = PHOTOMETRIC_RGB;
  }
  bool const gray = photometric == PHOTOMETRIC_MINISBLACK || photometric == PHOTOMETRIC_MINISWHITE;
  m_palette = photometric == PHOTOMETRIC_PALETTE;
  ChannelTypeEnum type = VW_CHANNEL_UNKNOWN;
  if (m_bits == 1 || m_bits == 2 || m_bits == 4 || (m_palette && m_bits == 8)) {
    if (!(gray || m_palette) || (m_palette && m_samples != 1) ||
        (sample_format != SAMPLEFORMAT_UINT && sample_format != SAMPLEFORMAT_VOID))
      fail(std::to_string(m_bits) + "-bit samples are supported only in gray and palette images");
    type = VW_CHANNEL_UINT8;
  } else {
    type = channel_type_of(m_bits, sample_format);
  }
  if (type == VW_CHANNEL_UNKNOWN || (m_palette && m_bits > 8))
    fail("unsupported sample type (" + std::to_string(m_bits) + " bits, format " +
         std::to_string(sample_format) + ")");
  m_invert = photometric == PHOTOMETRIC_MINISWHITE && !channel_type_is_float(type);

  bool const alpha = has_extra && (extra_types[0] == EXTRASAMPLE_ASSOCALPHA ||
                                   extra_types[0] == EXTRASAMPLE_UNASSALPHA);
  PixelFormatEnum pf = VW_PIXEL_SCALAR;
  if (m_palette) {
    uint16 *r = nullptr, *g = nullptr, *b = nullptr;
    if (!TIFFGetField(tif, TIFFTAG_COLORMAP, &r, &g, &b) || !r || !g || !b) fail("palette image without a colormap");
    std::size_t const n = std::size_t(1) << m_bits;
    m_colormap.assign(r, r + n);
    m_colormap.insert(m_colormap.end(), g, g + n);
    m_colormap.insert(m_colormap.end(), b, b + n);
    // 16-bit entries that are all 8-bit values times 257, or (old writers) all below 256.
    bool scaled = true, small = true;
    for (uint16 v : m_colormap) {
      scaled = scaled && v % 257 == 0;
      small = small && v < 256;
    }
    m_colormap_8bit = scaled || small;
    if (scaled && !small)
      for (uint16& v : m_colormap) v = uint16(v / 257);
    pf = VW_PIXEL_RGB;
    type = m_colormap_8bit ? VW_CHANNEL_UINT8 : VW_CHANNEL_UINT16;
  } else if (photometric == PHOTOMETRIC_RGB) {
    if (m_samples == 3) pf = VW_PIXEL_RGB;
    else if (m_samples == 4) pf = VW_PIXEL_RGBA;
  } else if (gray) {
    if (m_samples == 1) pf = VW_PIXEL_GRAY;
    else if (m_samples == 2 && (!has_extra || alpha)) pf = VW_PIXEL_GRAYA;
  }
  m_color_samples = (pf == VW_PIXEL_SCALAR) ? std::max(1, int32(m_samples) - int32(extra_count)) : 1;
  m_format.pixel_format = pf;
  m_format.channel_type = type;
  m_format.cols = int32(m_width);
  m_format.rows = int32(m_height);
  m_format.planes = pf == VW_PIXEL_SCALAR ? int32(m_samples) : 1;

  // Block geometry, checked against what libtiff computes.
  m_tiled = TIFFIsTiled(tif);
  if (m_tiled) {
    if (!TIFFGetField(tif, TIFFTAG_TILEWIDTH, &m_bw) || !TIFFGetField(tif, TIFFTAG_TILELENGTH, &m_bh) ||
        m_bw == 0 || m_bh == 0)
      fail("missing or zero tile size");
  } else {
    uint32 rps = 0;
    TIFFGetFieldDefaulted(tif, TIFFTAG_ROWSPERSTRIP, &rps);
    if (rps == 0) fail("zero rows per strip");
    m_bw = m_width;
    m_bh = std::min(rps, m_height);
  }
  if (m_bw > 0x7fffffffu || m_bh > 0x7fffffffu) fail("absurd tile size");
  uint64 const row_samples = uint64(m_bw) * (m_separate ? 1 : m_samples);
  uint64 const row_bytes = ceil_div(row_samples * m_bits, 8);
  uint64 const plane_bytes = row_bytes * m_bh;
  uint64 const tplanes = m_separate ? m_samples : 1;
  if (plane_bytes * tplanes > DiskImageResourceTIFF::max_block_bytes)
    fail("a " + std::string(m_tiled ? "tile" : "strip") + " would decode to " +
         std::to_string(plane_bytes * tplanes) + " bytes (limit " +
         std::to_string(DiskImageResourceTIFF::max_block_bytes) + ")");
  uint64 const libtiff_bytes = m_tiled ? uint64(TIFFTileSize64(tif)) : uint64(TIFFVStripSize64(tif, m_bh));
  if (libtiff_bytes != plane_bytes) fail("unsupported layout (subsampled or unusual sample packing)");
  m_row_bytes = std::size_t(row_bytes);
  m_plane_bytes = std::size_t(plane_bytes);
  m_across = uint32(ceil_div(m_width, m_bw));
  m_down = uint32(ceil_div(m_height, m_bh));
  uint64 const blocks = uint64(m_across) * m_down * tplanes;
  uint64 const listed = m_tiled ? TIFFNumberOfTiles(tif) : TIFFNumberOfStrips(tif);
  if (listed != blocks)
    fail("the file lists " + std::to_string(listed) + (m_tiled ? " tiles" : " strips") + ", not " +
         std::to_string(blocks));
  read_tags(tif);
}

Vector2i Reader::preferred_read_size() const {
  if (m_tiled) return block_size();
  std::size_t const strip = std::max<std::size_t>(1, m_plane_bytes * (m_separate ? m_samples : 1));
  uint64 const strips = std::max<uint64>(1, ceil_div(64 * 1024, strip));
  return Vector2i(int32(m_width), int32(std::min<uint64>(m_height, strips * m_bh)));
}

uint32 Reader::rows_in(uint32 by) const { return std::min(m_bh, m_height - by * m_bh); }

void Reader::decode(Handle& h, uint32 bx, uint32 by, uint16 plane, unsigned char* dest) const {
  uint32 const x = bx * m_bw, y = by * m_bh;
  uint32 const index = m_tiled ? TIFFComputeTile(h.tif, x, y, 0, plane) : TIFFComputeStrip(h.tif, y, plane);
  std::size_t const expected = m_tiled ? m_plane_bytes : m_row_bytes * rows_in(by);
  char const* what = m_tiled ? "tile " : "strip ";
  int err = 0;
  uint64 const offset = TIFFGetStrileOffsetWithErr(h.tif, index, &err);
  uint64 const count = err ? 0 : TIFFGetStrileByteCountWithErr(h.tif, index, &err);
  if (err) fail(what + std::to_string(index) + ": " + h.sink.text("no offset or byte count"));
  if (offset == 0 && count == 0) {  // a block never written (GDAL's sparse files): zeros
    std::memset(dest, 0, expected);
    return;
  }
  if (offset > m_file_size || count > m_file_size - offset)
    fail(what + std::to_string(index) + " (" + std::to_string(count) + " bytes at offset " +
         std::to_string(offset) + ") lies past the end of the file (" + std::to_string(m_file_size) +
         " bytes)");
  if (m_compression == COMPRESSION_NONE && count < expected)
    fail(what + std::to_string(index) + " holds " + std::to_string(count) + " bytes, not " +
         std::to_string(expected));
  h.sink.clear();
  tmsize_t const n = m_tiled ? TIFFReadEncodedTile(h.tif, index, dest, tmsize_t(expected))
                             : TIFFReadEncodedStrip(h.tif, index, dest, tmsize_t(expected));
  if (n != tmsize_t(expected))
    fail(what + std::to_string(index) + ": " + h.sink.text("decoded to the wrong size"));
}

// Decodes block (bx, by) (all its planes) and describes it in the resource's format.
ImageBuffer Reader::load_block(Handle& h, uint32 bx, uint32 by) const {
  uint32 const rows = m_tiled ? m_bh : rows_in(by);
  std::size_t const tplanes = m_separate ? m_samples : 1;
  if (h.raw.size() < m_plane_bytes * tplanes) h.raw.resize(m_plane_bytes * tplanes);
  for (std::size_t p = 0; p < tplanes; ++p) decode(h, bx, by, uint16(p), h.raw.data() + p * m_plane_bytes);

  unsigned char* data = h.raw.data();
  std::size_t rstride = m_row_bytes, pstride = m_plane_bytes;
  std::size_t const row_samples = std::size_t(m_bw) * (m_separate ? 1 : m_samples);
  std::size_t const sz = m_bits < 8 ? 1 : m_bits / 8;
  if (m_bits < 8) {  // to one byte per sample
    std::size_t const plane = row_samples * rows;
    if (h.work.size() < plane * tplanes) h.work.resize(plane * tplanes);
    for (std::size_t p = 0; p < tplanes; ++p)
      for (uint32 y = 0; y < rows; ++y)
        unpack_bits(data + p * pstride + y * rstride, h.work.data() + p * plane + y * row_samples,
                    row_samples, m_bits, !m_palette);
    data = h.work.data();
    rstride = row_samples;
    pstride = plane;
  }
  if (m_invert) {  // MINISWHITE: flip the bits of the gray samples, not of alpha
    std::size_t const n = m_separate ? 1 : m_samples;
    std::size_t const color = std::size_t(m_color_samples) * sz;
    for (std::size_t p = 0; p < (m_separate ? std::size_t(m_color_samples) : 1); ++p)
      for (uint32 y = 0; y < rows; ++y) {
        unsigned char* row = data + p * pstride + y * rstride;
        if (m_separate) {
          for (std::size_t i = 0; i < row_samples * sz; ++i) row[i] = static_cast<unsigned char>(~row[i]);
        } else {
          for (std::size_t x = 0; x < m_bw; ++x)
            for (std::size_t i = 0; i < color; ++i) row[x * n * sz + i] = static_cast<unsigned char>(~row[x * n * sz + i]);
        }
      }
  }
  ImageFormat f = m_format;
  f.cols = int32(m_bw);
  f.rows = int32(rows);
  if (m_palette) {
    std::size_t const n = std::size_t(1) << m_bits;
    std::size_t const out_sz = m_colormap_8bit ? 1 : 2;
    std::size_t const out_row = std::size_t(m_bw) * 3 * out_sz;
    if (h.work2.size() < out_row * rows) h.work2.resize(out_row * rows);
    for (uint32 y = 0; y < rows; ++y) {
      unsigned char const* idx = data + y * rstride;
      unsigned char* out = h.work2.data() + y * out_row;
      for (std::size_t x = 0; x < m_bw; ++x)
        for (std::size_t c = 0; c < 3; ++c) {
          uint16 const v = m_colormap[c * n + idx[x]];
          if (out_sz == 1) out[x * 3 + c] = static_cast<unsigned char>(v);
          else std::memcpy(out + (x * 3 + c) * 2, &v, 2);
        }
    }
    return ImageBuffer(h.work2.data(), f, std::ptrdiff_t(3 * out_sz), std::ptrdiff_t(out_row), 0);
  }
  if (!m_separate)
    return ImageBuffer(data, f, std::ptrdiff_t(m_samples * sz), std::ptrdiff_t(rstride),
                       f.pixel_format == VW_PIXEL_SCALAR ? std::ptrdiff_t(sz) : 0);
  if (f.pixel_format == VW_PIXEL_SCALAR)
    return ImageBuffer(data, f, std::ptrdiff_t(sz), std::ptrdiff_t(rstride), std::ptrdiff_t(pstride));
  // Planar gray+alpha / RGB / RGBA: interleave the planes.
  std::size_t const out_row = std::size_t(m_bw) * m_samples * sz;
  if (h.work2.size() < out_row * rows) h.work2.resize(out_row * rows);
  for (uint32 y = 0; y < rows; ++y) {
    unsigned char const* in = data + y * rstride;
    unsigned char* out = h.work2.data() + y * out_row;
    switch (sz) {
      case 1: interleave_row<1>(in, pstride, out, m_bw, m_samples); break;
      case 2: interleave_row<2>(in, pstride, out, m_bw, m_samples); break;
      case 4: interleave_row<4>(in, pstride, out, m_bw, m_samples); break;
      default: interleave_row<8>(in, pstride, out, m_bw, m_samples); break;
    }
  }
  return ImageBuffer(h.work2.data(), f, std::ptrdiff_t(m_samples * sz), std::ptrdiff_t(out_row), 0);
}

void Reader::read(ImageBuffer const& dst, BBox2i const& bbox, ConvertOptions const& conversion) const {
  if (bbox.min()(0) < 0 || bbox.min()(1) < 0 || bbox.width() < 0 || bbox.height() < 0 ||
      bbox.max()(0) > int32(m_width) || bbox.max()(1) > int32(m_height))
    vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\": read region (" << bbox.min()(0)
                           << "," << bbox.min()(1) << ") " << bbox.width() << "x" << bbox.height()
                           << " is outside the " << m_width << "x" << m_height << " image");
  if (dst.cols() != bbox.width() || dst.rows() != bbox.height() || dst.planes() != m_format.planes)
    vw_throw(ArgumentErr() << "TIFF file \"" << m_filename << "\": destination is " << dst.cols() << "x"
                           << dst.rows() << "x" << dst.planes() << " for a " << bbox.width() << "x"
                           << bbox.height() << "x" << m_format.planes << " region");
  if (bbox.width() == 0 || bbox.height() == 0) return;

  std::size_t const sz = m_bits / 8;
  std::ptrdiff_t const px = std::ptrdiff_t(m_samples * sz);
  // The decoder's output is the caller's layout: decode straight into dst.
  bool const direct_layout =
      !m_palette && m_bits >= 8 && !m_invert && !m_separate &&
      dst.format.pixel_format == m_format.pixel_format && dst.format.channel_type == m_format.channel_type &&
      dst.cstride == px && dst.rstride == std::ptrdiff_t(m_row_bytes) &&
      (m_format.planes == 1 || dst.pstride == std::ptrdiff_t(sz));
  int32 const x0 = bbox.min()(0), y0 = bbox.min()(1);

  Lease lease(*this);
  Handle& h = *lease;
  for (uint32 by = uint32(y0) / m_bh; by * m_bh < uint32(bbox.max()(1)); ++by)
    for (uint32 bx = uint32(x0) / m_bw; bx * m_bw < uint32(bbox.max()(0)); ++bx) {
      int32 const bx0 = int32(bx * m_bw), by0 = int32(by * m_bh);
      // What the decoder writes: full tiles (padding included), strips clipped at the bottom.
      BBox2i const decoded(bx0, by0, int32(m_bw), int32(m_tiled ? m_bh : rows_in(by)));
      if (direct_layout && bbox.contains(decoded)) {
        decode(h, bx, by, 0,
               static_cast<unsigned char*>(dst.data) + (by0 - y0) * dst.rstride + (bx0 - x0) * dst.cstride);
        continue;
      }
      ImageBuffer const block = load_block(h, bx, by);
      BBox2i const part = intersection(bbox, BBox2i(bx0, by0, int32(m_bw), int32(rows_in(by))));
      copy_pixels(crop(dst, part.min()(0) - x0, part.min()(1) - y0, part.width(), part.height()),
                  crop(block, part.min()(0) - bx0, part.min()(1) - by0, part.width(), part.height()),
                  conversion);
    }
  lease.done();
}

} // namespace vw::tiff
