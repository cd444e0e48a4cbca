// DiskImageResourceJPEG: JPEG files through libjpeg(-turbo). Reads 8-bit gray, YCbCr/RGB
// (as RGB) and CMYK/YCCK (converted to RGB); writes 8-bit gray or RGB (alpha composited onto
// black, i.e. dropped from premultiplied pixels) at a chosen quality, atomically (a temporary
// file in the destination's folder renamed into place once complete). A file that ends
// before its image data does is an IOErr, not a padded image.
#ifndef VW_FILEIO_DISKIMAGERESOURCEJPEG_H
#define VW_FILEIO_DISKIMAGERESOURCEJPEG_H

#include <vw/FileIO/DiskImageResource.h>

#include <memory>
#include <string>

namespace vw {

class DiskImageResourceJPEG : public DiskImageResource {
public:
  /// The largest image, in pixels, a JPEG header may declare.
  static constexpr uint64 max_pixels = uint64(1) << 31;
  /// The most scans a (progressive) file may have before reading stops with IOErr.
  static constexpr int max_scans = 1000;

  /// Opens an existing JPEG file and reads its header (IOErr if it is not a readable JPEG).
  explicit DiskImageResourceJPEG(std::string const& filename);
  /// Prepares a new 8-bit JPEG file: gray for scalar, gray and gray+alpha; RGB for RGB and
  /// RGBA. Nothing is written until write().
  DiskImageResourceJPEG(std::string const& filename, ImageFormat const& format,
                        ImageWriteOptions const& options = {});

  /// Decodes the file and converts the pixels of bbox into dst.
  void read(ImageBuffer const& dst, BBox2i const& bbox) const override;
  /// Encodes src as the whole image (bbox must cover it). The file appears complete or not
  /// at all.
  void write(ImageBuffer const& src, BBox2i const& bbox) override;

  /// Quality 1 (smallest) .. 100 (best); default 95. ArgumentErr outside 1..100.
  void set_quality(int quality);
  int quality() const { return m_quality; }

  static std::unique_ptr<DiskImageResource> construct_open(std::string const& filename);
  static std::unique_ptr<DiskImageResource> construct_create(std::string const& filename,
                                                             ImageFormat const& format,
                                                             ImageWriteOptions const& options = {});

private:
  int m_quality = 95;
};

} // namespace vw

#endif // VW_FILEIO_DISKIMAGERESOURCEJPEG_H
