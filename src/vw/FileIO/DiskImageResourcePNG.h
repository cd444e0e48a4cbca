// DiskImageResourcePNG: PNG files through libpng. Reads 1/2/4/8/16-bit gray, gray+alpha, RGB,
// RGBA and palette images (palette and tRNS transparency expanded to RGB/RGBA); writes 8- or
// 16-bit gray, gray+alpha, RGB or RGBA, atomically (a temporary file in the destination's
// folder renamed into place once complete).
#ifndef VW_FILEIO_DISKIMAGERESOURCEPNG_H
#define VW_FILEIO_DISKIMAGERESOURCEPNG_H

#include <vw/FileIO/DriverResource.h>

#include <memory>
#include <string>

namespace vw {

class DiskImageResourcePNG : public detail::RowStreamResource<DiskImageResourcePNG> {
public:
  /// The largest image, in pixels, a PNG header may declare.
  static constexpr uint64 max_pixels = uint64(1) << 31;

  /// Opens an existing PNG file and reads its header (IOErr if it is not a readable PNG).
  explicit DiskImageResourcePNG(std::string const& filename);
  /// The same from a PNG file's bytes in memory (kept by the resource), named source.name().
  explicit DiskImageResourcePNG(MemorySource const& source);
  /// Prepares a new PNG file of the closest format PNG has to `format`: gray (for scalar
  /// and gray), gray+alpha, RGB (for RGB and other three-channel formats) or RGBA; 8 bits for
  /// 8-bit channels, 16 bits otherwise. Nothing is written until write().
  DiskImageResourcePNG(std::string const& filename, ImageFormat const& format,
                       ImageWriteOptions const& options = {});

  /// Decodes the file and converts the pixels of bbox into dst.
  void read(ImageBuffer const& dst, BBox2i const& bbox) const override;
  ~DiskImageResourcePNG() override;

  /// Encodes src as rows bbox of the image: bbox spans whole rows, and the writes come top
  /// to bottom (a write at row 0 starts the file anew). The file appears once the last row
  /// is written, complete, or not at all.
  /// (block_write_size(): bands of stream_rows rows, as RowStreamResource says.)
  void write(ImageBuffer const& src, BBox2i const& bbox) override;

  /// zlib level 0 (none) .. 9 (smallest); default 6.
  void set_compression_level(int level);
  int compression_level() const { return m_compression_level; }

private:
  void read_header();
  struct Encoder;
  int m_compression_level = 6;
  std::unique_ptr<Encoder> m_encoder;  // between the first band's write and the last's
};

} // namespace vw

#endif // VW_FILEIO_DISKIMAGERESOURCEPNG_H
