// The PNG driver. libpng reports errors by longjmp; every function that calls setjmp here is
// plain C-style code whose locals have no destructors, and all state that must survive the
// jump lives in a PngState the caller owns. Errors become IOErr naming the file.
//
// Writing streams: write() takes bands of whole rows in order (sequential_writes()), the
// encoder living in the resource from the first band to the last.
//
// Pixels move in bands of rows through a RowSink / RowSource the caller owns: when the
// caller's buffer has the file's layout, libpng decodes straight into it (and encodes straight
// from it); otherwise one band at a time goes through a scratch buffer and convert(). No
// whole-image temporary except for interlaced reads, which libpng must do in one piece.
#include <vw/FileIO/DiskImageResourcePNG.h>
#include <vw/FileIO/MemorySource.h>
#include <vw/FileIO/detail/AtomicFile.h>
#include <vw/FileIO/detail/ClaimedSize.h>
#include <vw/FileIO/detail/RowBandSource.h>
#include <vw/Core/Exception.h>

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <algorithm>
#include <memory>
#include <vector>

#include <unistd.h>

namespace vw {
namespace {

struct PngState {
  std::FILE* fp = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  char message[512] = {0};
  // Header, after the reading transforms.
  png_uint_32 width = 0, height = 0;
  int channels = 0, bit_depth = 0;
  bool too_large = false;
};

// Where decoded rows go. rows(ctx, y, n, out) fills out[0..n) with the addresses rows y..y+n-1
// are decoded into; done(ctx, y, n) is called once they are. Rows past `last_row` are not
// decoded. Interlaced files are decoded whole, into the rows all_rows(ctx) returns (an array
// of one address per row of the image, owned by the sink); done(ctx, 0, height) follows.
struct RowSink {
  void* ctx;
  void (*rows)(void* ctx, png_uint_32 y, png_uint_32 n, png_bytep* out);
  void (*done)(void* ctx, png_uint_32 y, png_uint_32 n);
  png_bytep* (*all_rows)(void* ctx);
  png_uint_32 last_row;  // one past the last row wanted
};
// Where rows to encode come from: rows(ctx, y, n, out) fills out[0..n) with rows y..y+n-1.
struct RowSource {
  void* ctx;
  void (*rows)(void* ctx, png_uint_32 y, png_uint_32 n, png_bytep* out);
};
// Rows handed to libpng per call: enough to amortize the calls, few enough for a small scratch.
constexpr png_uint_32 kBandRows = 16;

void vw_png_error(png_structp png, png_const_charp msg) {
  auto* st = static_cast<PngState*>(png_get_error_ptr(png));
  std::snprintf(st->message, sizeof(st->message), "%s", msg ? msg : "unknown libpng error");
  png_longjmp(png, 1);
}
void vw_png_warning(png_structp, png_const_charp) {}

void set_read_transforms(png_structp png, png_infop info) {
  int const color = png_get_color_type(png, info);
  int const depth = png_get_bit_depth(png, info);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  if (depth == 16) png_set_swap(png);
#endif
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
}

// Reads the header into st; with a sink also decodes the image into it.
// Returns false with st->message set on failure. No C++ objects live in this frame.
bool png_read_c(PngState* st, RowSink const* sink, std::size_t rowbytes_expected) {
  st->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, st, vw_png_error, vw_png_warning);
  if (!st->png) { std::snprintf(st->message, sizeof(st->message), "out of memory"); return false; }
  st->info = png_create_info_struct(st->png);
  if (!st->info) { std::snprintf(st->message, sizeof(st->message), "out of memory"); return false; }
  if (setjmp(png_jmpbuf(st->png))) return false;
  png_init_io(st->png, st->fp);
  png_set_sig_bytes(st->png, 8);
  png_read_info(st->png, st->info);
  png_uint_32 const w = png_get_image_width(st->png, st->info);
  png_uint_32 const h = png_get_image_height(st->png, st->info);
  if (!detail::claimed_size_ok(w, h, DiskImageResourcePNG::max_pixels, st->message, sizeof(st->message))) {
    st->width = w;
    st->height = h;
    st->too_large = true;
    return false;
  }
  set_read_transforms(st->png, st->info);
  st->width = w;
  st->height = h;
  st->channels = png_get_channels(st->png, st->info);
  st->bit_depth = png_get_bit_depth(st->png, st->info);
  if (!sink) return true;
  if (png_get_rowbytes(st->png, st->info) != rowbytes_expected) {
    std::snprintf(st->message, sizeof(st->message), "row size changed between reads");
    return false;
  }
  if (png_get_interlace_type(st->png, st->info) != PNG_INTERLACE_NONE) {
    png_read_image(st->png, sink->all_rows(sink->ctx));
    png_read_end(st->png, nullptr);
    sink->done(sink->ctx, 0, h);
    return true;
  }
  png_bytep band[kBandRows];
  png_uint_32 const last = sink->last_row < h ? sink->last_row : h;
  for (png_uint_32 y = 0; y < last; y += kBandRows) {
    png_uint_32 const n = last - y < kBandRows ? last - y : kBandRows;
    sink->rows(sink->ctx, y, n, band);
    png_read_rows(st->png, band, nullptr, n);
    sink->done(sink->ctx, y, n);
  }
  // The rest of the file is checked only when the whole image was wanted.
  if (last == h) png_read_end(st->png, nullptr);
  return true;
}

// Writing in three steps, each with its own setjmp: the header, bands of rows (any number
// of calls, top to bottom), the end. Return false with st->message set on failure.
bool png_write_start_c(PngState* st, int color_type, int level) {
  st->png = png_create_write_struct(PNG_LIBPNG_VER_STRING, st, vw_png_error, vw_png_warning);
  if (!st->png) { std::snprintf(st->message, sizeof(st->message), "out of memory"); return false; }
  st->info = png_create_info_struct(st->png);
  if (!st->info) { std::snprintf(st->message, sizeof(st->message), "out of memory"); return false; }
  if (setjmp(png_jmpbuf(st->png))) return false;
  png_init_io(st->png, st->fp);
  png_set_compression_level(st->png, level);
  png_set_IHDR(st->png, st->info, st->width, st->height, st->bit_depth, color_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(st->png, st->info);
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  if (st->bit_depth == 16) png_set_swap(st->png);
#endif
  return true;
}

// Rows 0..count-1 of source.
bool png_write_rows_c(PngState* st, RowSource const* source, png_uint_32 count) {
  if (setjmp(png_jmpbuf(st->png))) return false;
  png_bytep band[kBandRows];
  for (png_uint_32 y = 0; y < count; y += kBandRows) {
    png_uint_32 const n = count - y < kBandRows ? count - y : kBandRows;
    source->rows(source->ctx, y, n, band);
    png_write_rows(st->png, band, n);
  }
  return true;
}

bool png_write_end_c(PngState* st) {
  if (setjmp(png_jmpbuf(st->png))) return false;
  png_write_end(st->png, nullptr);
  return true;
}

// Owns a PngState's resources (outside the setjmp frames).
struct PngReader {
  FilePtr file;
  PngState st;
  ~PngReader() {
    if (st.png) png_destroy_read_struct(&st.png, st.info ? &st.info : nullptr, nullptr);
  }
};

PixelFormatEnum format_of_channels(int channels) {
  switch (channels) {
    case 1: return VW_PIXEL_GRAY;
    case 2: return VW_PIXEL_GRAYA;
    case 3: return VW_PIXEL_RGB;
    case 4: return VW_PIXEL_RGBA;
    default: return VW_PIXEL_UNKNOWN;
  }
}

// Opens the file (or memory), checks the signature and reads the header (and the pixels
// into sink).
void open_png(PngReader& r, InputSource const& in, RowSink const* sink, std::size_t rowbytes) {
  std::string const& filename = in.name;
  r.file = in.open("PNG");
  r.st.fp = r.file.get();
  // Fewer, larger reads than stdio's default 4 KB.
  if (sink) std::setvbuf(r.st.fp, nullptr, _IOFBF, std::size_t(1) << 18);
  unsigned char sig[8];
  if (std::fread(sig, 1, 8, r.st.fp) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    vw_throw(IOErr() << "\"" << filename << "\" is not a PNG file (bad signature)");
  if (!png_read_c(&r.st, sink, rowbytes))
    vw_throw(IOErr() << "Error reading PNG file \"" << filename << "\": " << r.st.message);
}

} // namespace

DiskImageResourcePNG::DiskImageResourcePNG(std::string const& filename) : RowStreamResource(filename) {
  read_header();
}

DiskImageResourcePNG::DiskImageResourcePNG(MemorySource const& source)
    : RowStreamResource(source) {
  read_header();
}

void DiskImageResourcePNG::read_header() {
  std::string const& filename = m_filename;
  PngReader r;
  open_png(r, InputSource{m_filename, m_memory ? &*m_memory : nullptr}, nullptr, 0);
  m_format.cols = int32(r.st.width);
  m_format.rows = int32(r.st.height);
  m_format.planes = 1;
  m_format.pixel_format = format_of_channels(r.st.channels);
  m_format.channel_type = r.st.bit_depth == 16 ? VW_CHANNEL_UINT16 : VW_CHANNEL_UINT8;
  if (m_format.pixel_format == VW_PIXEL_UNKNOWN || (r.st.bit_depth != 8 && r.st.bit_depth != 16))
    vw_throw(IOErr() << "PNG file \"" << filename << "\" has an unsupported layout ("
                     << r.st.channels << " channels of " << r.st.bit_depth << " bits)");
}

DiskImageResourcePNG::DiskImageResourcePNG(std::string const& filename, ImageFormat const& format,
                                           ImageWriteOptions const& options)
    : RowStreamResource(filename) {
  if (format.cols <= 0 || format.rows <= 0 ||
      uint64(format.cols) * uint64(format.rows) > max_pixels)
    vw_throw(ArgumentErr() << "PNG file \"" << filename << "\": cannot create a " << format.cols
                           << "x" << format.rows << " image");
  if (format.planes != 1)
    vw_throw(ArgumentErr() << "PNG file \"" << filename << "\": cannot hold " << format.planes
                           << " planes");
  m_format = format;
  switch (format.pixel_format) {
    case VW_PIXEL_SCALAR: case VW_PIXEL_GRAY: m_format.pixel_format = VW_PIXEL_GRAY; break;
    case VW_PIXEL_GRAYA: case VW_PIXEL_RGBA: break;
    case VW_PIXEL_RGB: case VW_PIXEL_HSV: case VW_PIXEL_XYZ: m_format.pixel_format = VW_PIXEL_RGB; break;
    default:
      vw_throw(ArgumentErr() << "PNG file \"" << filename << "\": unsupported pixel format "
                             << pixel_format_name(format.pixel_format));
  }
  m_format.channel_type = (format.channel_type == VW_CHANNEL_UINT8 || format.channel_type == VW_CHANNEL_INT8)
                              ? VW_CHANNEL_UINT8 : VW_CHANNEL_UINT16;
  if (options.compression_level >= 0) set_compression_level(options.compression_level);
}

void DiskImageResourcePNG::set_compression_level(int level) {
  if (level < 0 || level > 9)
    vw_throw(ArgumentErr() << "PNG compression level " << level << " is not in 0..9");
  m_compression_level = level;
}

namespace {

// True when buf holds pixels of format f laid out as libpng's rows: same pixel format and
// channel type, pixels packed (rows may have any stride).
bool packed_as(ImageBuffer const& buf, ImageFormat const& f, std::size_t px) {
  return buf.format.pixel_format == f.pixel_format && buf.format.channel_type == f.channel_type &&
         buf.format.planes == 1 && buf.cstride == std::ptrdiff_t(px);
}

// Decodes into the caller's buffer when it has the file's layout and the bbox spans whole
// rows; otherwise a band of rows at a time into scratch, converted into the caller's buffer.
struct ReadSink {
  ConvertOptions conversion;
  ImageBuffer dst;
  ImageFormat file;  // the file's format, one row wide
  BBox2i bbox;
  std::size_t px = 0, rowbytes = 0;
  bool direct = false;
  std::unique_ptr<unsigned char[]> scratch;  // kBandRows rows, or the whole interlaced image
  std::vector<png_bytep> all;

  unsigned char* dst_row(png_uint_32 y) const {
    return static_cast<unsigned char*>(dst.data) + std::ptrdiff_t(y - png_uint_32(bbox.min()(1))) * dst.rstride;
  }
  bool wanted(png_uint_32 y) const { return int32(y) >= bbox.min()(1) && int32(y) < bbox.max()(1); }

  static void rows(void* ctx, png_uint_32 y, png_uint_32 n, png_bytep* out) {
    auto* s = static_cast<ReadSink*>(ctx);
    for (png_uint_32 i = 0; i < n; ++i)
      out[i] = s->direct && s->wanted(y + i) ? s->dst_row(y + i) : s->scratch.get() + i * s->rowbytes;
  }
  static void done(void* ctx, png_uint_32 y, png_uint_32 n) {
    auto* s = static_cast<ReadSink*>(ctx);
    if (s->direct) return;
    // The rows of this band inside the bbox, converted in one call.
    int32 const first = std::max(int32(y), s->bbox.min()(1));
    int32 const end = std::min(int32(y + n), s->bbox.max()(1));
    if (first >= end) return;
    bool const whole = !s->all.empty();  // interlaced: scratch holds the whole image
    unsigned char const* src_row0 = s->scratch.get() + std::size_t(whole ? first : first - int32(y)) * s->rowbytes;
    ImageFormat f = s->file;
    f.cols = s->bbox.width();
    f.rows = end - first;
    ImageBuffer src(const_cast<unsigned char*>(src_row0) + std::size_t(s->bbox.min()(0)) * s->px, f,
                    std::ptrdiff_t(s->px), std::ptrdiff_t(s->rowbytes), std::ptrdiff_t(s->rowbytes) * f.rows);
    ImageBuffer d = s->dst;
    d.data = s->dst_row(png_uint_32(first));
    d.format.rows = f.rows;
    convert(d, src, s->conversion);
  }
  static png_bytep* all_rows(void* ctx) {
    auto* s = static_cast<ReadSink*>(ctx);
    png_uint_32 const h = png_uint_32(s->file.rows);
    s->direct = false;
    s->scratch.reset(new unsigned char[s->rowbytes * h]);
    s->all.resize(h);
    for (png_uint_32 y = 0; y < h; ++y) s->all[y] = s->scratch.get() + std::size_t(y) * s->rowbytes;
    return s->all.data();
  }
};

// The encoder's row callback over a RowBandSource.
void band_rows(void* ctx, png_uint_32 y, png_uint_32 n, png_bytep* out) {
  static_cast<detail::RowBandSource*>(ctx)->rows(y, n, out);
}

} // namespace

void DiskImageResourcePNG::read(ImageBuffer const& dst, BBox2i const& bbox) const {
  if (bbox.min()(0) < 0 || bbox.min()(1) < 0 || bbox.max()(0) > cols() || bbox.max()(1) > rows() ||
      bbox.width() < 0 || bbox.height() < 0)
    vw_throw(ArgumentErr() << "PNG file \"" << m_filename << "\": read region outside the "
                           << cols() << "x" << rows() << " image");
  if (dst.cols() != bbox.width() || dst.rows() != bbox.height() || dst.planes() != planes())
    vw_throw(ArgumentErr() << "PNG file \"" << m_filename << "\": destination is " << dst.cols()
                           << "x" << dst.rows() << "x" << dst.planes() << " for a " << bbox.width()
                           << "x" << bbox.height() << " region");
  if (bbox.width() == 0 || bbox.height() == 0) return;
  ReadSink s;
  s.dst = dst;
  s.conversion = read_conversion(dst);
  s.file = m_format;
  s.bbox = bbox;
  s.px = channel_size(channel_type()) * std::size_t(num_channels(pixel_format()));
  s.rowbytes = s.px * std::size_t(cols());
  s.direct = bbox.min()(0) == 0 && bbox.width() == cols() && packed_as(dst, m_format, s.px);
  s.scratch.reset(new unsigned char[s.rowbytes * kBandRows]);
  RowSink const sink{&s, ReadSink::rows, ReadSink::done, ReadSink::all_rows, png_uint_32(bbox.max()(1))};
  PngReader r;
  open_png(r, InputSource{m_filename, m_memory ? &*m_memory : nullptr}, &sink, s.rowbytes);
  if (int32(r.st.width) != cols() || int32(r.st.height) != rows())
    vw_throw(IOErr() << "PNG file \"" << m_filename << "\" changed while open");
}

// The file being written: its temporary and libpng's state, from the first band's write()
// to the last's. Dropped unfinished (an error, an abandoned write), it leaves no file.
struct DiskImageResourcePNG::Encoder {
  AtomicFileWriter out;
  PngState st;
  int32 next_row = 0;
  explicit Encoder(std::string const& filename) : out(filename, "PNG") {
    std::setvbuf(out.file(), nullptr, _IOFBF, std::size_t(1) << 18);  // before any output
    st.fp = out.file();
  }
  ~Encoder() {
    if (st.png) png_destroy_write_struct(&st.png, st.info ? &st.info : nullptr);
  }
  [[noreturn]] static void fail(std::unique_ptr<Encoder>& e) {
    std::unique_ptr<Encoder> const dying = std::move(e);
    dying->out.fail(dying->st.message);
  }
};

DiskImageResourcePNG::~DiskImageResourcePNG() = default;

void DiskImageResourcePNG::write(ImageBuffer const& src, BBox2i const& bbox) {
  check_band("PNG", src, bbox, m_encoder ? m_encoder->next_row : 0);
  std::size_t const px = channel_size(channel_type()) * std::size_t(num_channels(pixel_format()));
  detail::RowBandSource source(src, m_format, packed_as(src, m_format, px), kBandRows, write_conversion(src));
  if (bbox.min()(1) == 0) {
    m_encoder.reset();  // a write from the top starts the file again
    m_encoder = std::make_unique<Encoder>(m_filename);
    PngState& st = m_encoder->st;
    st.width = png_uint_32(cols());
    st.height = png_uint_32(rows());
    st.bit_depth = channel_type() == VW_CHANNEL_UINT8 ? 8 : 16;
    int color = PNG_COLOR_TYPE_GRAY;
    switch (pixel_format()) {
      case VW_PIXEL_GRAYA: color = PNG_COLOR_TYPE_GRAY_ALPHA; break;
      case VW_PIXEL_RGB: color = PNG_COLOR_TYPE_RGB; break;
      case VW_PIXEL_RGBA: color = PNG_COLOR_TYPE_RGBA; break;
      default: break;
    }
    if (!png_write_start_c(&st, color, m_compression_level)) Encoder::fail(m_encoder);
  }
  RowSource const rs{&source, band_rows};
  if (!png_write_rows_c(&m_encoder->st, &rs, png_uint_32(bbox.height()))) Encoder::fail(m_encoder);
  m_encoder->next_row = bbox.max()(1);
  if (bbox.max()(1) < rows()) return;
  if (!png_write_end_c(&m_encoder->st)) Encoder::fail(m_encoder);
  std::unique_ptr<Encoder> const done = std::move(m_encoder);
  png_destroy_write_struct(&done->st.png, done->st.info ? &done->st.info : nullptr);
  done->out.commit();
}

} // namespace vw
