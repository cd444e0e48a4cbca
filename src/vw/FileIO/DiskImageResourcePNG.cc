// The PNG driver. libpng reports errors by longjmp; every function that calls setjmp here is
// plain C-style code whose locals have no destructors, and all state that must survive the
// jump lives in a PngState the caller owns. Errors become IOErr naming the file.
#include <vw/FileIO/DiskImageResourcePNG.h>
#include <vw/FileIO/AtomicFile.h>
#include <vw/Core/Exception.h>

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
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

// Reads the header into st; with rows != nullptr also decodes the image into them.
// Returns false with st->message set on failure. No C++ objects live in this frame.
bool png_read_c(PngState* st, png_bytepp rows_out, std::size_t rowbytes_expected) {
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
  if (w == 0 || h == 0 || w > 0x7fffffffu || h > 0x7fffffffu ||
      uint64(w) * uint64(h) > DiskImageResourcePNG::max_pixels) {
    st->width = w;
    st->height = h;
    st->too_large = true;
    std::snprintf(st->message, sizeof(st->message), "header declares %lux%lu pixels (limit %llu)",
                  (unsigned long)w, (unsigned long)h,
                  (unsigned long long)DiskImageResourcePNG::max_pixels);
    return false;
  }
  set_read_transforms(st->png, st->info);
  st->width = w;
  st->height = h;
  st->channels = png_get_channels(st->png, st->info);
  st->bit_depth = png_get_bit_depth(st->png, st->info);
  if (!rows_out) return true;
  if (png_get_rowbytes(st->png, st->info) != rowbytes_expected) {
    std::snprintf(st->message, sizeof(st->message), "row size changed between reads");
    return false;
  }
  png_read_image(st->png, rows_out);
  png_read_end(st->png, nullptr);
  return true;
}

bool png_write_c(PngState* st, png_bytepp rows, int color_type, int level) {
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
  png_write_image(st->png, rows);
  png_write_end(st->png, nullptr);
  return true;
}

// Owns a PngState's resources (outside the setjmp frames).
struct PngReader {
  PngState st;
  ~PngReader() {
    if (st.png) png_destroy_read_struct(&st.png, st.info ? &st.info : nullptr, nullptr);
    if (st.fp) std::fclose(st.fp);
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

// Opens filename, checks the signature and reads the header (and the pixels into rows).
void open_png(PngReader& r, std::string const& filename, png_bytepp rows, std::size_t rowbytes) {
  r.st.fp = std::fopen(filename.c_str(), "rb");
  if (!r.st.fp)
    vw_throw(IOErr() << "Unable to open PNG file \"" << filename << "\": " << std::strerror(errno));
  unsigned char sig[8];
  if (std::fread(sig, 1, 8, r.st.fp) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    vw_throw(IOErr() << "\"" << filename << "\" is not a PNG file (bad signature)");
  if (!png_read_c(&r.st, rows, rowbytes))
    vw_throw(IOErr() << "Error reading PNG file \"" << filename << "\": " << r.st.message);
}

} // namespace

DiskImageResourcePNG::DiskImageResourcePNG(std::string const& filename) : DiskImageResource(filename) {
  PngReader r;
  open_png(r, filename, nullptr, 0);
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
    : DiskImageResource(filename) {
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

void DiskImageResourcePNG::read(ImageBuffer const& dst, BBox2i const& bbox) const {
  if (bbox.min()(0) < 0 || bbox.min()(1) < 0 || bbox.max()(0) > cols() || bbox.max()(1) > rows() ||
      bbox.width() < 0 || bbox.height() < 0)
    vw_throw(ArgumentErr() << "PNG file \"" << m_filename << "\": read region outside the "
                           << cols() << "x" << rows() << " image");
  std::size_t const px = channel_size(channel_type()) * std::size_t(num_channels(pixel_format()));
  std::size_t const rowbytes = px * std::size_t(cols());
  std::vector<unsigned char> pixels(rowbytes * std::size_t(rows()));
  std::vector<png_bytep> rows_ptr(static_cast<std::size_t>(rows()));
  for (int32 y = 0; y < rows(); ++y) rows_ptr[y] = pixels.data() + std::size_t(y) * rowbytes;
  {
    PngReader r;
    open_png(r, m_filename, rows_ptr.data(), rowbytes);
    if (int32(r.st.width) != cols() || int32(r.st.height) != rows())
      vw_throw(IOErr() << "PNG file \"" << m_filename << "\" changed while open");
  }
  ImageFormat f = m_format;
  f.cols = bbox.width();
  f.rows = bbox.height();
  ImageBuffer src(pixels.data() + std::size_t(bbox.min()(1)) * rowbytes + std::size_t(bbox.min()(0)) * px,
                  f, std::ptrdiff_t(px), std::ptrdiff_t(rowbytes), std::ptrdiff_t(rowbytes) * rows());
  convert(dst, src, true);
}

void DiskImageResourcePNG::write(ImageBuffer const& src, BBox2i const& bbox) {
  if (bbox.min()(0) != 0 || bbox.min()(1) != 0 || bbox.width() != cols() || bbox.height() != rows())
    vw_throw(ArgumentErr() << "PNG file \"" << m_filename
                           << "\": only whole-image writes are supported");
  std::size_t const px = channel_size(channel_type()) * std::size_t(num_channels(pixel_format()));
  std::size_t const rowbytes = px * std::size_t(cols());
  std::vector<unsigned char> pixels(rowbytes * std::size_t(rows()));
  convert(ImageBuffer::contiguous(pixels.data(), m_format), src, true);
  std::vector<png_bytep> rows_ptr(static_cast<std::size_t>(rows()));
  for (int32 y = 0; y < rows(); ++y) rows_ptr[y] = pixels.data() + std::size_t(y) * rowbytes;

  AtomicFileWriter out(m_filename, "PNG");
  PngState st;
  st.fp = out.file();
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
  bool const ok = png_write_c(&st, rows_ptr.data(), color, m_compression_level);
  if (st.png) png_destroy_write_struct(&st.png, st.info ? &st.info : nullptr);
  if (!ok) out.fail(st.message);
  out.commit();
}

std::unique_ptr<DiskImageResource> DiskImageResourcePNG::construct_open(std::string const& filename) {
  return std::make_unique<DiskImageResourcePNG>(filename);
}

std::unique_ptr<DiskImageResource> DiskImageResourcePNG::construct_create(std::string const& filename,
                                                                          ImageFormat const& format,
                                                                          ImageWriteOptions const& options) {
  return std::make_unique<DiskImageResourcePNG>(filename, format, options);
}

} // namespace vw
