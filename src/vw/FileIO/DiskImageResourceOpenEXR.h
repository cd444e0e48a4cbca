// DiskImageResourceOpenEXR: OpenEXR files through the OpenEXR C++ library (Imf).
//
// Reading. Scanline and tiled files; of a multi-part file, part 0 (part_count() tells how many
// there are); of a mipmapped or ripmapped tiled file, level 0. Channels of type HALF, FLOAT
// and UINT, not subsampled; deep files are refused. The pixel format follows the channel
// names: "Y" is gray, "Y","A" gray+alpha, "R","G","B" RGB, "R","G","B","A" RGBA; any other
// set of channels is VW_PIXEL_SCALAR with one plane per channel, the planes in the order of
// the channel names compared byte by byte (the order the file keeps them in); channel_names()
// lists the file's channel of every channel/plane. The channel type is UINT32 when every
// channel is UINT, otherwise FLOAT32 (HALF widened to float, UINT converted to float). Pixel
// (0, 0) of the resource is the minimum corner of the file's data window
// (data_window_origin()); the display window is not used. read(bbox) decodes only the
// scanline chunks or tiles that bbox touches, and may be called from several threads at once:
// each call borrows an Imf file object from a small pool of this resource (opening one if none
// is idle). Decoding uses OpenEXR's global thread pool as the caller configured it
// (Imf::setGlobalThreadCount; this driver never changes it). A file's bytes in memory
// (MemorySource) read the same way, with the same checks and messages naming the source.
//
// Writing. Gray ("Y"), gray+alpha ("Y","A"), RGB, RGBA, and scalar images: one plane as "Y",
// several planes as channels "C0", "C1", ... (zero-padded to sort in plane order, so they read
// back as the same planes). HSV and XYZ pixels are written as RGB-named channels holding
// their three values (no colour conversion). UINT32 images are stored as UINT channels,
// exactly; every other channel type as FLOAT (or HALF after set_half(true)), integer values
// rescaled to 0..1 (uint8 255 -> 1.0) as everywhere in vw, so an 8-bit image reads back as
// floats in 0..1. Compression by ImageWriteOptions::compression: "none", "rle", "zips",
// "zip" (the default, as in OpenEXR's own tools) or "piz"; compression_level 0..9 sets the
// zlib level of "zip" and "zips" (-1: OpenEXR's default).
//
// Layout and commit. With options.tiled the file is tiled with tiles of options.block_size
// and random tile order: block_write_size() is the tile size and write() takes any
// tile-aligned region, in any order. Otherwise the file is made of scanlines, which OpenEXR
// must receive top to bottom: block_write_size() is the whole image, and write() takes a
// whole image or full-width bands in increasing row order. The file is written to a
// temporary in the destination's folder and renamed into place by the write() that
// completes the image; flush() is an IOErr naming the missing blocks when the image is
// incomplete, and a resource destroyed before completion leaves no file.
#ifndef VW_FILEIO_DISKIMAGERESOURCEOPENEXR_H
#define VW_FILEIO_DISKIMAGERESOURCEOPENEXR_H

#include <vw/FileIO/DiskImageResource.h>

#include <memory>
#include <string>
#include <vector>

namespace vw {

class DiskImageResourceOpenEXR : public DiskImageResource {
public:
  /// The largest data window, in pixels, a file may declare (and a new file may have).
  static constexpr uint64 max_pixels = uint64(1) << 31;
  /// The largest uncompressed scanline chunk or tile a file may declare: OpenEXR allocates
  /// buffers of that size when it opens a file.
  static constexpr uint64 max_chunk_bytes = uint64(256) << 20;
  /// The most channels a file may have.
  static constexpr int max_channels = 1024;

  /// Opens an existing OpenEXR file and checks its header (IOErr if it is not a readable
  /// OpenEXR file of a supported kind).
  explicit DiskImageResourceOpenEXR(std::string const& filename);
  /// The same from an OpenEXR file's bytes in memory (kept by the resource, or borrowed as
  /// the MemorySource says), with the same checks; messages name source.name().
  explicit DiskImageResourceOpenEXR(MemorySource const& source);
  /// Prepares a new file (see the layout above). ArgumentErr for a size, pixel format,
  /// compression or block size it cannot take. Nothing is written until write().
  DiskImageResourceOpenEXR(std::string const& filename, ImageFormat const& format,
                           ImageWriteOptions const& options = {});
  ~DiskImageResourceOpenEXR() override;

  /// The tile size of a tiled file; for a scanline file, full-width bands of 64 rows or
  /// more (whole chunks).
  Vector2i native_block_size() const override;
  Vector2i block_write_size() const override;

  void read(ImageBuffer const& dst, BBox2i const& bbox) const override;
  void write(ImageBuffer const& src, BBox2i const& bbox) override;
  /// Nothing to do once the image is complete (the last write() committed it); IOErr when
  /// blocks are missing.
  void flush() override;

  /// Store floating channels as HALF (16-bit) instead of FLOAT; only before the first
  /// write(), else ArgumentErr. Values beyond half's range become infinities.
  void set_half(bool half);
  bool half() const { return m_half; }

  bool is_tiled() const { return m_tiled; }
  /// The file's channel name of each channel of a pixel (or of each plane, for scalar).
  std::vector<std::string> const& channel_names() const { return m_channel_names; }
  /// The file coordinates of the resource's pixel (0, 0) (the data window's minimum).
  Vector2i data_window_origin() const { return m_origin; }
  /// How many parts the file has (only part 0 is read).
  int part_count() const { return m_part_count; }

  static std::unique_ptr<DiskImageResource> construct_open(std::string const& filename);
  static std::unique_ptr<DiskImageResource> construct_open_memory(MemorySource const& source);
  static std::unique_ptr<DiskImageResource> construct_create(std::string const& filename,
                                                             ImageFormat const& format,
                                                             ImageWriteOptions const& options = {});

private:
  struct Reader;
  struct Writer;

  void open_reader();
  void check_read_region(BBox2i const& bbox) const;
  void start_writing();
  void finish_writing();
  [[noreturn]] void fail_writing(std::string const& reason);

  bool m_tiled = false;
  bool m_half = false;
  bool m_committed = false;      // the new file is in place
  bool m_writer_failed = false;  // a write failed and the temporary was removed
  Vector2i m_tile_size;
  Vector2i m_origin;
  int m_part_count = 1;
  std::vector<std::string> m_channel_names;
  // Write settings.
  int m_compression = 0;         // Imf::Compression
  int m_zip_level = -1;
  std::unique_ptr<Reader> m_reader;
  std::unique_ptr<Writer> m_writer;
};

} // namespace vw

#endif // VW_FILEIO_DISKIMAGERESOURCEOPENEXR_H
