// The JPEG driver. libjpeg reports errors through error_exit, which here longjmps back to
// the function that called setjmp; those functions are plain C-style code whose locals have
// no destructors, and all state that must survive the jump lives in a JpegState the caller
// owns. A premature end of file or data (libjpeg warnings: it would pad the image) and too many
// scans are errors too. Errors become IOErr naming the file.
//
// Writing streams: write() takes bands of whole rows in order (sequential_writes()), the
// encoder living in the resource from the first band to the last.
//
// Pixels move in bands of rows through a RowSink / RowSource the caller owns: when the
// caller's buffer has the file's layout (8-bit gray or RGB, pixels packed), libjpeg decodes
// straight into it and encodes straight from it; otherwise one band at a time goes through a
// scratch buffer and convert(). There is never a whole-image temporary.
#include <vw/FileIO/DiskImageResourceJPEG.h>
#include <vw/FileIO/MemorySource.h>
#include <vw/FileIO/detail/AtomicFile.h>
#include <vw/FileIO/detail/ClaimedSize.h>
#include <vw/FileIO/detail/RowBandSource.h>
#include <vw/Core/Exception.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <algorithm>
#include <memory>
#include <vector>

#include <jpeglib.h>
#include <jerror.h>
#include <unistd.h>

namespace vw {
namespace {

struct JpegError {
  jpeg_error_mgr pub;  // first, so a j_common_ptr's err points at the JpegError
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX + 64];
};

struct JpegState {
  std::FILE* fp = nullptr;
  jpeg_decompress_struct d;
  jpeg_compress_struct c;
  bool d_created = false, c_created = false;
  JpegError err;
  jpeg_progress_mgr progress;
  // Header.
  JDIMENSION width = 0, height = 0;
  int components = 0;
  J_COLOR_SPACE color = JCS_UNKNOWN;
  bool adobe = false;
  int out_components = 0;  // per decoded pixel
};

// Where decoded rows go: rows(ctx, y, n, out) fills out[0..n) with the addresses rows
// y..y+n-1 are decoded into (rows of out_components bytes per pixel); done(ctx, y, n) is
// called once they are. Decoding stops after `last_row` rows.
struct RowSink {
  void* ctx;
  void (*rows)(void* ctx, JDIMENSION y, JDIMENSION n, JSAMPROW* out);
  void (*done)(void* ctx, JDIMENSION y, JDIMENSION n);
  JDIMENSION last_row;
};
// Where rows to encode come from: rows(ctx, y, n, out) fills out[0..n) with rows y..y+n-1.
struct RowSource {
  void* ctx;
  void (*rows)(void* ctx, JDIMENSION y, JDIMENSION n, JSAMPROW* out);
};
// Rows handed to libjpeg per call: enough to amortize the calls, few for a small scratch.
constexpr JDIMENSION kBandRows = 16;

[[noreturn]] void vw_jpeg_error_exit(j_common_ptr cinfo) {
  auto* err = reinterpret_cast<JpegError*>(cinfo->err);
  char buffer[JMSG_LENGTH_MAX];
  (*cinfo->err->format_message)(cinfo, buffer);
  std::snprintf(err->message, sizeof(err->message), "%s", buffer);
  std::longjmp(err->jump, 1);
}

void vw_jpeg_emit_message(j_common_ptr cinfo, int level) {
  // Warnings are level -1; a premature end of the file or of the entropy-coded data (a
  // marker where data should be) is an error: libjpeg would pad the image.
  if (level < 0 && (cinfo->err->msg_code == JWRN_JPEG_EOF || cinfo->err->msg_code == JWRN_HIT_MARKER))
    vw_jpeg_error_exit(cinfo);
}

void vw_jpeg_progress(j_common_ptr cinfo) {
  if (!cinfo->is_decompressor) return;
  auto* d = reinterpret_cast<j_decompress_ptr>(cinfo);
  if (d->input_scan_number > DiskImageResourceJPEG::max_scans) {
    auto* err = reinterpret_cast<JpegError*>(cinfo->err);
    std::snprintf(err->message, sizeof(err->message), "more than %d scans",
                  DiskImageResourceJPEG::max_scans);
    std::longjmp(err->jump, 1);
  }
}

void install_error_handler(JpegError* err) {
  jpeg_std_error(&err->pub);
  err->pub.error_exit = vw_jpeg_error_exit;
  err->pub.emit_message = vw_jpeg_emit_message;
  err->message[0] = '\0';
}

void fail(JpegState* st, char const* msg) {
  std::snprintf(st->err.message, sizeof(st->err.message), "%s", msg);
}

// Reads the header into st; with a sink, also the pixels into it (out_components is set
// before the sink's first call). Returns false with st->err.message set on failure. No C++
// objects live in this frame.
bool jpeg_read_c(JpegState* st, RowSink const* sink) {
  install_error_handler(&st->err);
  st->d.err = &st->err.pub;
  if (setjmp(st->err.jump)) return false;
  jpeg_create_decompress(&st->d);
  st->d_created = true;
  st->progress.progress_monitor = vw_jpeg_progress;
  st->d.progress = &st->progress;
  // Bound libjpeg's own memory (progressive files keep all coefficients).
  st->d.mem->max_memory_to_use = 1L << 30;
  jpeg_stdio_src(&st->d, st->fp);
  jpeg_save_markers(&st->d, JPEG_APP0 + 14, 0);
  jpeg_read_header(&st->d, TRUE);
  st->width = st->d.image_width;
  st->height = st->d.image_height;
  st->components = st->d.num_components;
  st->color = st->d.jpeg_color_space;
  st->adobe = st->d.saw_Adobe_marker;
  if (!detail::claimed_size_ok(st->width, st->height, DiskImageResourceJPEG::max_pixels, st->err.message,
                               sizeof(st->err.message)))
    return false;
  switch (st->color) {
    case JCS_GRAYSCALE: st->d.out_color_space = JCS_GRAYSCALE; break;
    case JCS_YCbCr: case JCS_RGB: st->d.out_color_space = JCS_RGB; break;
    case JCS_CMYK: case JCS_YCCK: st->d.out_color_space = JCS_CMYK; break;
    default: fail(st, "unsupported color space"); return false;
  }
  if (!sink) return true;
  jpeg_start_decompress(&st->d);
  if (st->d.output_width != st->width || st->d.output_height != st->height) {
    fail(st, "output size differs from the header");
    return false;
  }
  st->out_components = st->d.output_components;
  JDIMENSION const last = sink->last_row < st->height ? sink->last_row : st->height;
  JSAMPROW band[kBandRows];
  while (st->d.output_scanline < last) {
    JDIMENSION const y = st->d.output_scanline;
    JDIMENSION const n = last - y < kBandRows ? last - y : kBandRows;
    sink->rows(sink->ctx, y, n, band);
    JDIMENSION got = 0;
    while (got < n) {
      JDIMENSION const k = jpeg_read_scanlines(&st->d, band + got, n - got);
      if (k == 0) { fail(st, "decoder returned no rows"); return false; }
      got += k;
    }
    sink->done(sink->ctx, y, n);
  }
  // The rest of the file is checked only when the whole image was wanted.
  if (last == st->height) jpeg_finish_decompress(&st->d);
  else jpeg_abort_decompress(&st->d);
  return true;
}

// Writing in three steps, each with its own setjmp: the header, bands of rows (any number
// of calls, top to bottom), the end. Return false with st->err.message set on failure.
bool jpeg_write_start_c(JpegState* st, int components, int quality) {
  install_error_handler(&st->err);
  st->c.err = &st->err.pub;
  if (setjmp(st->err.jump)) return false;
  jpeg_create_compress(&st->c);
  st->c_created = true;
  jpeg_stdio_dest(&st->c, st->fp);
  st->c.image_width = st->width;
  st->c.image_height = st->height;
  st->c.input_components = components;
  st->c.in_color_space = components == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&st->c);
  jpeg_set_quality(&st->c, quality, TRUE);
  jpeg_start_compress(&st->c, TRUE);
  return true;
}

// Rows 0..count-1 of source.
bool jpeg_write_rows_c(JpegState* st, RowSource const* source, JDIMENSION count) {
  if (setjmp(st->err.jump)) return false;
  JSAMPROW band[kBandRows];
  for (JDIMENSION y = 0; y < count; y += kBandRows) {
    JDIMENSION const n = count - y < kBandRows ? count - y : kBandRows;
    source->rows(source->ctx, y, n, band);
    JDIMENSION done = 0;
    while (done < n) {
      JDIMENSION const k = jpeg_write_scanlines(&st->c, band + done, n - done);
      if (k == 0) { fail(st, "encoder took no rows"); return false; }
      done += k;
    }
  }
  return true;
}

bool jpeg_write_end_c(JpegState* st) {
  if (setjmp(st->err.jump)) return false;
  jpeg_finish_compress(&st->c);
  return true;
}

// Owns a JpegState's resources (outside the setjmp frames).
struct JpegOwner {
  FilePtr file;  // when reading; a writer's file is its AtomicFileWriter's
  JpegState st;
  ~JpegOwner() {
    if (st.d_created) jpeg_destroy_decompress(&st.d);
    if (st.c_created) jpeg_destroy_compress(&st.c);
  }
};

void open_jpeg(JpegOwner& r, InputSource const& in, RowSink const* sink) {
  std::string const& filename = in.name;
  r.file = in.open("JPEG");
  r.st.fp = r.file.get();
  // Fewer, larger reads than stdio's default 4 KB.
  if (sink) std::setvbuf(r.st.fp, nullptr, _IOFBF, std::size_t(1) << 18);
  if (!jpeg_read_c(&r.st, sink))
    vw_throw(IOErr() << "Error reading JPEG file \"" << filename << "\": " << r.st.err.message);
}

} // namespace

DiskImageResourceJPEG::DiskImageResourceJPEG(std::string const& filename)
    : RowStreamResource(filename) {
  read_header();
}

DiskImageResourceJPEG::DiskImageResourceJPEG(MemorySource const& source)
    : RowStreamResource(source) {
  read_header();
}

void DiskImageResourceJPEG::read_header() {
  JpegOwner r;
  open_jpeg(r, InputSource{m_filename, m_memory ? &*m_memory : nullptr}, nullptr);
  m_format.cols = int32(r.st.width);
  m_format.rows = int32(r.st.height);
  m_format.planes = 1;
  m_format.pixel_format = r.st.color == JCS_GRAYSCALE ? VW_PIXEL_GRAY : VW_PIXEL_RGB;
  m_format.channel_type = VW_CHANNEL_UINT8;
}

DiskImageResourceJPEG::DiskImageResourceJPEG(std::string const& filename, ImageFormat const& format,
                                             ImageWriteOptions const& options)
    : RowStreamResource(filename) {
  if (format.cols <= 0 || format.rows <= 0 || format.cols > JPEG_MAX_DIMENSION ||
      format.rows > JPEG_MAX_DIMENSION)
    vw_throw(ArgumentErr() << "JPEG file \"" << filename << "\": cannot create a " << format.cols
                           << "x" << format.rows << " image");
  if (format.planes != 1)
    vw_throw(ArgumentErr() << "JPEG file \"" << filename << "\": cannot hold " << format.planes
                           << " planes");
  m_format = format;
  switch (format.pixel_format) {
    case VW_PIXEL_SCALAR: case VW_PIXEL_GRAY: case VW_PIXEL_GRAYA:
      m_format.pixel_format = VW_PIXEL_GRAY; break;
    case VW_PIXEL_RGB: case VW_PIXEL_RGBA: m_format.pixel_format = VW_PIXEL_RGB; break;
    default:
      vw_throw(ArgumentErr() << "JPEG file \"" << filename << "\": unsupported pixel format "
                             << pixel_format_name(format.pixel_format));
  }
  m_format.channel_type = VW_CHANNEL_UINT8;
  set_quality(options.jpeg_quality);
}

void DiskImageResourceJPEG::set_quality(int quality) {
  if (quality < 1 || quality > 100)
    vw_throw(ArgumentErr() << "JPEG quality " << quality << " is not in 1..100");
  m_quality = quality;
}

namespace {

// Decodes into the caller's buffer when it has the file's layout and the bbox spans whole
// rows; otherwise a band at a time into scratch (CMYK turned into RGB there), converted into
// the caller's buffer.
struct ReadSink {
  ConvertOptions conversion;
  ImageBuffer dst;
  ImageFormat file;  // the file's format as exposed: 8-bit gray or RGB
  BBox2i bbox;
  std::string const* filename = nullptr;
  JpegState const* st = nullptr;  // for out_components, known once decoding starts
  bool direct = false;
  std::unique_ptr<unsigned char[]> scratch;  // kBandRows decoded rows
  std::unique_ptr<unsigned char[]> rgb;      // kBandRows rows of RGB from CMYK

  std::size_t px() const { return std::size_t(num_channels(file.pixel_format)); }
  unsigned char* dst_row(JDIMENSION y) const {
    return static_cast<unsigned char*>(dst.data) + std::ptrdiff_t(int32(y) - bbox.min()(1)) * dst.rstride;
  }
  bool wanted(JDIMENSION y) const { return int32(y) >= bbox.min()(1) && int32(y) < bbox.max()(1); }

  static void rows(void* ctx, JDIMENSION y, JDIMENSION n, JSAMPROW* out) {
    auto* s = static_cast<ReadSink*>(ctx);
    std::size_t const rowbytes = std::size_t(s->file.cols) * std::size_t(s->st->out_components);
    if (!s->scratch) {
      if (s->st->out_components != 4 && s->st->out_components != int(s->px()))
        vw_throw(IOErr() << "JPEG file \"" << *s->filename << "\": unexpected "
                         << s->st->out_components << "-component output");
      s->direct = s->direct && s->st->out_components == int(s->px());
      s->scratch.reset(new unsigned char[rowbytes * kBandRows]);
      if (s->st->out_components == 4) s->rgb.reset(new unsigned char[std::size_t(s->file.cols) * 3 * kBandRows]);
    }
    for (JDIMENSION i = 0; i < n; ++i)
      out[i] = s->direct && s->wanted(y + i) ? s->dst_row(y + i) : s->scratch.get() + i * rowbytes;
  }
  static void done(void* ctx, JDIMENSION y, JDIMENSION n) {
    auto* s = static_cast<ReadSink*>(ctx);
    if (s->direct) return;
    int32 const first = std::max(int32(y), s->bbox.min()(1));
    int32 const end = std::min(int32(y + n), s->bbox.max()(1));
    if (first >= end) return;
    std::size_t const cols = std::size_t(s->file.cols);
    unsigned char* band = s->scratch.get() + std::size_t(first - int32(y)) * cols * std::size_t(s->st->out_components);
    if (s->st->out_components == 4) {
      // CMYK (Adobe files store it inverted) to RGB.
      std::size_t const count = cols * std::size_t(end - first);
      for (std::size_t i = 0; i < count; ++i) {
        unsigned char const* p = band + 4 * i;
        unsigned c = p[0], m = p[1], yy = p[2], k = p[3];
        if (!s->st->adobe) { c = 255 - c; m = 255 - m; yy = 255 - yy; k = 255 - k; }
        s->rgb[3 * i + 0] = (unsigned char)((c * k + 127) / 255);
        s->rgb[3 * i + 1] = (unsigned char)((m * k + 127) / 255);
        s->rgb[3 * i + 2] = (unsigned char)((yy * k + 127) / 255);
      }
      band = s->rgb.get();
    }
    std::size_t const px = s->px();
    ImageFormat f = s->file;
    f.cols = s->bbox.width();
    f.rows = end - first;
    ImageBuffer src(band + std::size_t(s->bbox.min()(0)) * px, f, std::ptrdiff_t(px),
                    std::ptrdiff_t(cols * px), std::ptrdiff_t(cols * px) * f.rows);
    ImageBuffer d = s->dst;
    d.data = s->dst_row(JDIMENSION(first));
    d.format.rows = f.rows;
    convert(d, src, s->conversion);
  }
};

// The encoder's row callback over a RowBandSource.
void band_rows(void* ctx, JDIMENSION y, JDIMENSION n, JSAMPROW* out) {
  static_cast<detail::RowBandSource*>(ctx)->rows(y, n, out);
}

} // namespace

void DiskImageResourceJPEG::read(ImageBuffer const& dst, BBox2i const& bbox) const {
  if (bbox.min()(0) < 0 || bbox.min()(1) < 0 || bbox.max()(0) > cols() || bbox.max()(1) > rows() ||
      bbox.width() < 0 || bbox.height() < 0)
    vw_throw(ArgumentErr() << "JPEG file \"" << m_filename << "\": read region outside the "
                           << cols() << "x" << rows() << " image");
  if (dst.cols() != bbox.width() || dst.rows() != bbox.height() || dst.planes() != planes())
    vw_throw(ArgumentErr() << "JPEG file \"" << m_filename << "\": destination is " << dst.cols()
                           << "x" << dst.rows() << "x" << dst.planes() << " for a " << bbox.width()
                           << "x" << bbox.height() << " region");
  if (bbox.width() == 0 || bbox.height() == 0) return;
  JpegOwner r;
  ReadSink s;
  s.dst = dst;
  s.conversion = read_conversion(dst);
  s.file = m_format;
  s.bbox = bbox;
  s.st = &r.st;
  s.filename = &m_filename;
  s.direct = bbox.min()(0) == 0 && bbox.width() == cols() && dst.format.pixel_format == pixel_format() &&
             dst.format.channel_type == VW_CHANNEL_UINT8 &&
             dst.cstride == std::ptrdiff_t(num_channels(pixel_format()));
  RowSink const sink{&s, ReadSink::rows, ReadSink::done, JDIMENSION(bbox.max()(1))};
  open_jpeg(r, InputSource{m_filename, m_memory ? &*m_memory : nullptr}, &sink);
  if (int32(r.st.width) != cols() || int32(r.st.height) != rows())
    vw_throw(IOErr() << "JPEG file \"" << m_filename << "\" changed while open");
}

// The file being written: its temporary and libjpeg's state, from the first band's write()
// to the last's. Dropped unfinished (an error, an abandoned write), it leaves no file.
struct DiskImageResourceJPEG::Encoder {
  AtomicFileWriter out;
  JpegOwner w;
  int32 next_row = 0;
  explicit Encoder(std::string const& filename) : out(filename, "JPEG") {
    std::setvbuf(out.file(), nullptr, _IOFBF, std::size_t(1) << 18);  // before any output
    w.st.fp = out.file();
  }
  [[noreturn]] static void fail(std::unique_ptr<Encoder>& e) {
    std::unique_ptr<Encoder> const dying = std::move(e);
    dying->out.fail(dying->w.st.err.message);
  }
};

DiskImageResourceJPEG::~DiskImageResourceJPEG() = default;

void DiskImageResourceJPEG::write(ImageBuffer const& src, BBox2i const& bbox) {
  check_band("JPEG", src, bbox, m_encoder ? m_encoder->next_row : 0);
  int const components = num_channels(pixel_format());
  bool const direct = src.format.pixel_format == pixel_format() && src.format.channel_type == VW_CHANNEL_UINT8 &&
                     src.cstride == std::ptrdiff_t(components);
  detail::RowBandSource source(src, m_format, direct, kBandRows, write_conversion(src));
  if (bbox.min()(1) == 0) {
    m_encoder.reset();  // a write from the top starts the file again
    m_encoder = std::make_unique<Encoder>(m_filename);
    m_encoder->w.st.width = JDIMENSION(cols());
    m_encoder->w.st.height = JDIMENSION(rows());
    if (!jpeg_write_start_c(&m_encoder->w.st, components, m_quality)) Encoder::fail(m_encoder);
  }
  RowSource const rs{&source, band_rows};
  if (!jpeg_write_rows_c(&m_encoder->w.st, &rs, JDIMENSION(bbox.height()))) Encoder::fail(m_encoder);
  m_encoder->next_row = bbox.max()(1);
  if (bbox.max()(1) < rows()) return;
  if (!jpeg_write_end_c(&m_encoder->w.st)) Encoder::fail(m_encoder);
  std::unique_ptr<Encoder> const done = std::move(m_encoder);
  jpeg_destroy_compress(&done->w.st.c);
  done->w.st.c_created = false;
  done->out.commit();
}

} // namespace vw
