// DiskImageResourceJPEG: JPEG files through libjpeg(-turbo). Reads 8-bit gray, YCbCr/RGB
// (as RGB) and CMYK/YCCK (converted to RGB); writes 8-bit gray or RGB (alpha composited onto
// black, i.e. dropped from premultiplied pixels) at a chosen quality, atomically (a temporary
// file in the destination's folder renamed into place once complete). A file that ends
// before its image data does is an IOErr, not a padded image.
#ifndef VW_FILEIO_DISKIMAGERESOURCEJPEG_H
#define VW_FILEIO_DISKIMAGERESOURCEJPEG_H

#include <vw/FileIO/DriverResource.h>

#include <memory>
#include <string>

namespace vw {

class DiskImageResourceJPEG : public detail::RowStreamResource<DiskImageResourceJPEG> {
public:
  /// The largest image, in pixels, a JPEG header may declare.
  static constexpr uint64 max_pixels = uint64(1) << 31;
  /// The most scans a (progressive) file may have before reading stops with IOErr.
  static constexpr int max_scans = 1000;

  /// Opens an existing JPEG file and reads its header (IOErr if it is not a readable JPEG).
  explicit DiskImageResourceJPEG(std::string const& filename);
  /// The same from a JPEG file's bytes in memory (kept by the resource), named source.name().
  explicit DiskImageResourceJPEG(MemorySource const& source);
  /// Prepares a new 8-bit JPEG file: gray for scalar, gray and gray+alpha; RGB for RGB and
  /// RGBA. Nothing is written until write().
  DiskImageResourceJPEG(std::string const& filename, ImageFormat const& format,
                        ImageWriteOptions const& options = {});

  /// Decodes the file and converts the pixels of bbox into dst.
  void read(ImageBuffer const& dst, BBox2i const& bbox) const override;
  ~DiskImageResourceJPEG() override;

  /// Encodes src as rows bbox of the image: bbox spans whole rows, and the writes come top
  /// to bottom (a write at row 0 starts the file anew). The file appears once the last row
  /// is written, complete, or not at all.
  /// (block_write_size(): bands of stream_rows rows, as RowStreamResource says.)
  void write(ImageBuffer const& src, BBox2i const& bbox) override;

  /// Quality 1 (smallest) .. 100 (best); default 95. ArgumentErr outside 1..100.
  void set_quality(int quality);
  int quality() const { return m_quality; }

private:
  void read_header();
  struct Encoder;
  int m_quality = 95;
  std::unique_ptr<Encoder> m_encoder;  // between the first band's write and the last's
};

} // namespace vw

#endif // VW_FILEIO_DISKIMAGERESOURCEJPEG_H
