// DiskImageResourcePNG: PNG files through libpng. Reads 1/2/4/8/16-bit gray, gray+alpha, RGB,
// RGBA and palette images (palette and tRNS transparency expanded to RGB/RGBA); writes 8- or
// 16-bit gray, gray+alpha, RGB or RGBA, atomically (a temporary file in the destination's
// folder renamed into place once complete).
#ifndef VW_FILEIO_DISKIMAGERESOURCEPNG_H
#define VW_FILEIO_DISKIMAGERESOURCEPNG_H

#include <vw/FileIO/DiskImageResource.h>

#include <memory>
#include <string>

namespace vw {

class DiskImageResourcePNG : public DiskImageResource {
public:
  /// The largest image, in pixels, a PNG header may declare.
  static constexpr uint64 max_pixels = uint64(1) << 31;

  /// Opens an existing PNG file and reads its header (IOErr if it is not a readable PNG).
  explicit DiskImageResourcePNG(std::string const& filename);
  /// Prepares a new PNG file of the closest format PNG has to `format`: gray (for scalar
  /// and gray), gray+alpha, RGB (for RGB and other three-channel formats) or RGBA; 8 bits for
  /// 8-bit channels, 16 bits otherwise. Nothing is written until write().
  DiskImageResourcePNG(std::string const& filename, ImageFormat const& format,
                       ImageWriteOptions const& options = {});

  /// Decodes the file and converts the pixels of bbox into dst.
  void read(ImageBuffer const& dst, BBox2i const& bbox) const override;
  /// Encodes src as the whole image: bbox must cover the whole image (PNG has no partial
  /// writes). The file appears complete or not at all.
  void write(ImageBuffer const& src, BBox2i const& bbox) override;

  /// zlib level 0 (none) .. 9 (smallest); default 6.
  void set_compression_level(int level);
  int compression_level() const { return m_compression_level; }

  static std::unique_ptr<DiskImageResource> construct_open(std::string const& filename);
  static std::unique_ptr<DiskImageResource> construct_create(std::string const& filename,
                                                             ImageFormat const& format,
                                                             ImageWriteOptions const& options = {});

private:
  int m_compression_level = 6;
};

} // namespace vw

#endif // VW_FILEIO_DISKIMAGERESOURCEPNG_H
