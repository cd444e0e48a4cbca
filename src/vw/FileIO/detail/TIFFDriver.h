// Internals of the TIFF driver (DiskImageResourceTIFF.h), shared by its source files and not
// meant for users: libtiff handles whose messages are captured instead of printed, the
// decoder (a pool of read handles over one file's first directory) and the block encoder.
#ifndef VW_FILEIO_TIFFDRIVER_H
#define VW_FILEIO_TIFFDRIVER_H

#include <vw/FileIO/detail/AtomicFile.h>
#include <vw/FileIO/DiskImageResourceTIFF.h>
#include <vw/FileIO/ImageBuffer.h>
#include <vw/FileIO/MemorySource.h>
#include <vw/FileIO/WriteOptions.h>
#include <vw/Math/BBox.h>

#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

typedef struct tiff TIFF;  // as tiffio.h declares it

namespace vw::tiff {

/// Where one libtiff handle's errors go: the first error since clear() is kept for the
/// exception message; warnings are dropped. Nothing reaches stderr.
struct MessageSink {
  std::string first_error;
  void clear() { first_error.clear(); }
  std::string text(char const* fallback) const { return first_error.empty() ? fallback : first_error; }
};

/// Opens a TIFF by name (fd < 0) or on fd, with libtiff's allocations capped and its messages
/// sent to *sink (which must outlive the handle). nullptr on failure, the reason in *sink.
TIFF* open_tiff(std::string const& name, char const* mode, int fd, MessageSink* sink);
/// The same over bytes in memory, read-only (mode "r" or "rm"), mapped with no copy.
TIFF* open_tiff_memory(MemorySource const& source, char const* mode, MessageSink* sink);

/// dst = src (same size): row copies when the formats match and pixels are packed, else
/// convert() with rescaling.
void copy_pixels(ImageBuffer const& dst, ImageBuffer const& src, ConvertOptions const& conversion);

/// Registers the GeoTIFF tags and GDAL_NODATA with libtiff (once per process, through its
/// tag extender) so that they are read as typed values and written.
void register_geotiff_tags();
/// Why tags is not well formed ("" if it is): a GeoKey directory shorter than its header
/// says, tiepoints not a multiple of 6, a scale not of 3 values, a transformation not of 16.
std::string geotiff_problem(GeoTIFFTags const& tags);
/// The w x h region of b starting at pixel (x, y).
ImageBuffer crop(ImageBuffer const& b, int32 x, int32 y, int32 w, int32 h);

/// The first directory of a TIFF file, decoded block by block on a pool of handles.
class Reader {
public:
  explicit Reader(std::string filename);
  /// A reader over a TIFF file's bytes in memory (kept here), named source.name().
  explicit Reader(MemorySource const& source);
  ~Reader();

  ImageFormat const& format() const { return m_format; }
  Vector2i block_size() const { return Vector2i(int32(m_bw), int32(m_bh)); }
  bool tiled() const { return m_tiled; }
  /// Rows per strip times the strips that make about 64 KB (tiles: the tile).
  Vector2i preferred_read_size() const;
  void read(ImageBuffer const& dst, BBox2i const& bbox, ConvertOptions const& conversion) const;
  std::optional<double> nodata() const { return m_nodata; }
  GeoTIFFTags const& geotiff_tags() const { return m_geo; }

private:
  struct Handle;
  class Lease;
  std::unique_ptr<Handle> open_handle() const;
  void inspect(TIFF* tif);
  void read_tags(TIFF* tif);
  [[noreturn]] void fail(std::string const& reason) const;
  uint32 rows_in(uint32 by) const;
  void decode(Handle& h, uint32 bx, uint32 by, uint16 plane, unsigned char* dest) const;
  ImageBuffer load_block(Handle& h, uint32 bx, uint32 by) const;

  std::string m_filename;
  ImageFormat m_format;
  uint32 m_width = 0, m_height = 0;
  uint16 m_samples = 1, m_bits = 8, m_compression = 1;
  bool m_tiled = false, m_separate = false, m_palette = false, m_invert = false, m_jpeg_rgb = false;
  int32 m_color_samples = 1;               // the samples MINISWHITE inverts
  uint32 m_bw = 0, m_bh = 0, m_across = 0, m_down = 0;
  std::size_t m_row_bytes = 0, m_plane_bytes = 0;  // of one TIFF plane of a full block
  std::vector<uint16> m_colormap;          // palette: r, g, b runs of 2^bits entries
  bool m_colormap_8bit = false;
  uint64 m_file_size = 0;
  std::optional<MemorySource> m_memory;  // the bytes read from, when not a file
  TIFF* open(MessageSink* sink) const;
  void open_first();
  std::optional<double> m_nodata;
  GeoTIFFTags m_geo;

  mutable std::mutex m_mutex;
  mutable std::condition_variable m_idle_cv;
  mutable std::vector<std::unique_ptr<Handle>> m_idle;
  mutable int m_open = 0;
  int m_max_handles = 2;
};

/// A new TIFF file written block by block into an AtomicFileWriter's temporary.
class Writer {
public:
  Writer(std::string filename, ImageFormat const& format, ImageWriteOptions const& options);
  ~Writer();

  ImageFormat const& format() const { return m_format; }
  Vector2i block_size() const { return Vector2i(int32(m_bw), int32(m_bh)); }
  bool tiled() const { return m_tiled; }
  void set_bigtiff(bool force);
  /// Tags written with the file; ArgumentErr once writing has started.
  void set_nodata(double value);
  void set_geotiff_tags(GeoTIFFTags const& tags);
  GeoTIFFTags const& geotiff_tags() const { return m_geo; }
  void write(ImageBuffer const& src, BBox2i const& bbox, ConvertOptions const& conversion);
  void flush();
  /// True when write() may run on several threads at once: deflate with no predictor or
  /// the horizontal one, which this writer compresses itself (libdeflate) outside its lock, and
  /// hands libtiff only the compressed bytes.
  bool concurrent() const;

private:
  void open_file();
  void write_block(ImageBuffer const& src, BBox2i const& bbox, uint32 bx, uint32 by, ConvertOptions const& conversion);
  void compress_block(ImageBuffer const& src, BBox2i const& bbox, uint32 bx, uint32 by, ConvertOptions const& conversion);
  void check_not_started(char const* what) const;
  void mark_written(uint32 bx, uint32 by);
  [[noreturn]] void fail(std::string const& reason);

  std::string m_filename;
  ImageFormat m_format;
  uint16 m_samples = 1, m_bits = 8, m_sample_format = 1, m_photometric = 1, m_compression = 1;
  uint16 m_predictor = 1;
  int m_level = -1;
  std::vector<uint16> m_extra;  // EXTRASAMPLES
  std::optional<double> m_nodata;
  GeoTIFFTags m_geo;
  bool m_tiled = false, m_separate = false, m_force_bigtiff = false;
  uint32 m_bw = 0, m_bh = 0, m_across = 0, m_down = 0;
  std::size_t m_row_bytes = 0, m_plane_bytes = 0;

  std::unique_ptr<AtomicFileWriter> m_out;
  TIFF* m_tif = nullptr;
  std::unique_ptr<MessageSink> m_sink = std::make_unique<MessageSink>();
  std::vector<bool> m_written;
  std::size_t m_remaining = 0;
  bool m_committed = false, m_failed = false;
  std::vector<unsigned char> m_buffer;
  std::mutex m_mutex;  // the libtiff handle and the block bookkeeping, for concurrent writes
};

} // namespace vw::tiff

#endif // VW_FILEIO_TIFFDRIVER_H
