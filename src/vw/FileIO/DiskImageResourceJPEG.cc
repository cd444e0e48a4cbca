// The JPEG driver. libjpeg reports errors through error_exit, which here longjmps back to
// the function that called setjmp; those functions are plain C-style code whose locals have
// no destructors, and all state that must survive the jump lives in a JpegState the caller
// owns. A premature end of file or data (libjpeg warnings: it would pad the image) and too many
// scans are errors too. Errors become IOErr naming the file.
#include <vw/FileIO/DiskImageResourceJPEG.h>
#include <vw/FileIO/AtomicFile.h>
#include <vw/Core/Exception.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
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
  // Decoded pixels (malloc'd, grown as scanlines arrive), output components per pixel.
  unsigned char* pixels = nullptr;
  std::size_t capacity = 0;
  int out_components = 0;
};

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

// Reads the header into st; with decode, also the pixels into st->pixels. Returns false with
// st->err.message set on failure. No C++ objects live in this frame.
bool jpeg_read_c(JpegState* st, bool decode) {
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
  if (st->width == 0 || st->height == 0 || st->width > 0x7fffffffu || st->height > 0x7fffffffu ||
      uint64(st->width) * uint64(st->height) > DiskImageResourceJPEG::max_pixels) {
    std::snprintf(st->err.message, sizeof(st->err.message),
                  "header declares %lux%lu pixels (limit %llu)", (unsigned long)st->width,
                  (unsigned long)st->height, (unsigned long long)DiskImageResourceJPEG::max_pixels);
    return false;
  }
  switch (st->color) {
    case JCS_GRAYSCALE: st->d.out_color_space = JCS_GRAYSCALE; break;
    case JCS_YCbCr: case JCS_RGB: st->d.out_color_space = JCS_RGB; break;
    case JCS_CMYK: case JCS_YCCK: st->d.out_color_space = JCS_CMYK; break;
    default: fail(st, "unsupported color space"); return false;
  }
  if (!decode) return true;
  jpeg_start_decompress(&st->d);
  if (st->d.output_width != st->width || st->d.output_height != st->height) {
    fail(st, "output size differs from the header");
    return false;
  }
  st->out_components = st->d.output_components;
  std::size_t const rowbytes = std::size_t(st->width) * std::size_t(st->out_components);
  while (st->d.output_scanline < st->d.output_height) {
    std::size_t const need = rowbytes * (std::size_t(st->d.output_scanline) + 1);
    if (need > st->capacity) {
      std::size_t cap = st->capacity ? st->capacity * 2 : rowbytes * 16;
      std::size_t const total = rowbytes * std::size_t(st->height);
      if (cap > total) cap = total;
      if (cap < need) cap = need;
      auto* p = static_cast<unsigned char*>(std::realloc(st->pixels, cap));
      if (!p) { fail(st, "out of memory"); return false; }
      st->pixels = p;
      st->capacity = cap;
    }
    JSAMPROW row = st->pixels + rowbytes * std::size_t(st->d.output_scanline);
    jpeg_read_scanlines(&st->d, &row, 1);
  }
  jpeg_finish_decompress(&st->d);
  return true;
}

bool jpeg_write_c(JpegState* st, unsigned char* pixels, int components, int quality) {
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
  std::size_t const rowbytes = std::size_t(st->width) * std::size_t(components);
  while (st->c.next_scanline < st->c.image_height) {
    JSAMPROW row = pixels + rowbytes * std::size_t(st->c.next_scanline);
    jpeg_write_scanlines(&st->c, &row, 1);
  }
  jpeg_finish_compress(&st->c);
  return true;
}

// Owns a JpegState's resources (outside the setjmp frames).
struct JpegOwner {
  JpegState st;
  ~JpegOwner() {
    if (st.d_created) jpeg_destroy_decompress(&st.d);
    if (st.c_created) jpeg_destroy_compress(&st.c);
    std::free(st.pixels);
    if (st.fp) std::fclose(st.fp);
  }
};

void open_jpeg(JpegOwner& r, std::string const& filename, bool decode) {
  r.st.fp = std::fopen(filename.c_str(), "rb");
  if (!r.st.fp)
    vw_throw(IOErr() << "Unable to open JPEG file \"" << filename << "\": " << std::strerror(errno));
  if (!jpeg_read_c(&r.st, decode))
    vw_throw(IOErr() << "Error reading JPEG file \"" << filename << "\": " << r.st.err.message);
}

} // namespace

DiskImageResourceJPEG::DiskImageResourceJPEG(std::string const& filename)
    : DiskImageResource(filename) {
  JpegOwner r;
  open_jpeg(r, filename, false);
  m_format.cols = int32(r.st.width);
  m_format.rows = int32(r.st.height);
  m_format.planes = 1;
  m_format.pixel_format = r.st.color == JCS_GRAYSCALE ? VW_PIXEL_GRAY : VW_PIXEL_RGB;
  m_format.channel_type = VW_CHANNEL_UINT8;
}

DiskImageResourceJPEG::DiskImageResourceJPEG(std::string const& filename, ImageFormat const& format,
                                             ImageWriteOptions const& options)
    : DiskImageResource(filename) {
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

void DiskImageResourceJPEG::read(ImageBuffer const& dst, BBox2i const& bbox) const {
  if (bbox.min()(0) < 0 || bbox.min()(1) < 0 || bbox.max()(0) > cols() || bbox.max()(1) > rows() ||
      bbox.width() < 0 || bbox.height() < 0)
    vw_throw(ArgumentErr() << "JPEG file \"" << m_filename << "\": read region outside the "
                           << cols() << "x" << rows() << " image");
  JpegOwner r;
  open_jpeg(r, m_filename, true);
  if (int32(r.st.width) != cols() || int32(r.st.height) != rows())
    vw_throw(IOErr() << "JPEG file \"" << m_filename << "\" changed while open");
  std::size_t const n = std::size_t(cols()) * std::size_t(rows());
  unsigned char* pixels = r.st.pixels;
  std::vector<unsigned char> rgb;
  if (r.st.out_components == 4) {
    // CMYK (Adobe files store it inverted) to RGB.
    rgb.resize(n * 3);
    for (std::size_t i = 0; i < n; ++i) {
      unsigned char const* p = pixels + 4 * i;
      unsigned c = p[0], m = p[1], y = p[2], k = p[3];
      if (!r.st.adobe) { c = 255 - c; m = 255 - m; y = 255 - y; k = 255 - k; }
      rgb[3 * i + 0] = (unsigned char)((c * k + 127) / 255);
      rgb[3 * i + 1] = (unsigned char)((m * k + 127) / 255);
      rgb[3 * i + 2] = (unsigned char)((y * k + 127) / 255);
    }
    pixels = rgb.data();
  } else if (r.st.out_components != num_channels(pixel_format())) {
    vw_throw(IOErr() << "JPEG file \"" << m_filename << "\": unexpected "
                     << r.st.out_components << "-component output");
  }
  std::size_t const px = std::size_t(num_channels(pixel_format()));
  std::size_t const rowbytes = px * std::size_t(cols());
  ImageFormat f = m_format;
  f.cols = bbox.width();
  f.rows = bbox.height();
  ImageBuffer src(pixels + std::size_t(bbox.min()(1)) * rowbytes + std::size_t(bbox.min()(0)) * px,
                  f, std::ptrdiff_t(px), std::ptrdiff_t(rowbytes), std::ptrdiff_t(rowbytes) * rows());
  convert(dst, src, true);
}

void DiskImageResourceJPEG::write(ImageBuffer const& src, BBox2i const& bbox) {
  if (bbox.min()(0) != 0 || bbox.min()(1) != 0 || bbox.width() != cols() || bbox.height() != rows())
    vw_throw(ArgumentErr() << "JPEG file \"" << m_filename
                           << "\": only whole-image writes are supported");
  int const components = num_channels(pixel_format());
  std::size_t const rowbytes = std::size_t(components) * std::size_t(cols());
  std::vector<unsigned char> pixels(rowbytes * std::size_t(rows()));
  convert(ImageBuffer::contiguous(pixels.data(), m_format), src, true);

  AtomicFileWriter out(m_filename, "JPEG");
  JpegOwner w;
  w.st.fp = out.file();
  w.st.width = JDIMENSION(cols());
  w.st.height = JDIMENSION(rows());
  bool const ok = jpeg_write_c(&w.st, pixels.data(), components, m_quality);
  w.st.fp = nullptr;  // the AtomicFileWriter owns and closes it
  std::string const message = w.st.err.message;
  if (w.st.c_created) {
    jpeg_destroy_compress(&w.st.c);
    w.st.c_created = false;
  }
  if (!ok) out.fail(message);
  out.commit();
}

std::unique_ptr<DiskImageResource> DiskImageResourceJPEG::construct_open(std::string const& filename) {
  return std::make_unique<DiskImageResourceJPEG>(filename);
}

std::unique_ptr<DiskImageResource> DiskImageResourceJPEG::construct_create(std::string const& filename,
                                                                           ImageFormat const& format,
                                                                           ImageWriteOptions const& options) {
  return std::make_unique<DiskImageResourceJPEG>(filename, format, options);
}

} // namespace vw
