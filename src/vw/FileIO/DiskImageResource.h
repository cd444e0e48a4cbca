// DiskImageResource: an image file on disk, read and written through ImageBuffers, and the
// registry of drivers that open(filename) and create(filename, format) dispatch to by file
// extension (case-insensitive).
#ifndef VW_FILEIO_DISKIMAGERESOURCE_H
#define VW_FILEIO_DISKIMAGERESOURCE_H

#include <vw/FileIO/ImageBuffer.h>
#include <vw/FileIO/WriteOptions.h>
#include <vw/Math/BBox.h>
#include <vw/Math/Vector.h>

#include <memory>
#include <string>

namespace vw {

/// The hints create() takes about a new file (the spec's name for ImageFormat).
using GenericImageFormat = ImageFormat;

/// An open image file. read() may be called from several threads at once (drivers whose
/// library cannot do that serialize internally); write() is called by one thread at a time
/// unless concurrent_writes() says otherwise.
class DiskImageResource {
public:
  using OpenFn = std::unique_ptr<DiskImageResource> (*)(std::string const& filename);
  using CreateFn = std::unique_ptr<DiskImageResource> (*)(std::string const& filename,
                                                          ImageFormat const& format,
                                                          ImageWriteOptions const& options);

  virtual ~DiskImageResource();
  DiskImageResource(DiskImageResource const&) = delete;
  DiskImageResource& operator=(DiskImageResource const&) = delete;

  int32 cols() const { return m_format.cols; }
  int32 rows() const { return m_format.rows; }
  int32 planes() const { return m_format.planes; }
  PixelFormatEnum pixel_format() const { return m_format.pixel_format; }
  ChannelTypeEnum channel_type() const { return m_format.channel_type; }
  ImageFormat const& format() const { return m_format; }
  std::string const& filename() const { return m_filename; }
  /// The block size the file is best read in (the whole image unless the driver says less).
  virtual Vector2i native_block_size() const { return Vector2i(cols(), rows()); }
  /// The blocks write() takes: write_image calls write() once for each block of the grid of
  /// this size (BlockGrid), in any order, one call at a time. The whole image (the default)
  /// means a single write() of all of it.
  virtual Vector2i block_write_size() const { return Vector2i(cols(), rows()); }
  /// True when write() may be called from several threads at once for different blocks
  /// (the driver compresses outside its own lock); write_image then writes in parallel.
  virtual bool concurrent_writes() const { return false; }

  /// The pixels of bbox into dst (sized bbox.width() x bbox.height() x planes()), converted
  /// to dst's format with rescaling. IOErr when the file cannot be read.
  virtual void read(ImageBuffer const& dst, BBox2i const& bbox) const = 0;
  /// src (sized like bbox) into the pixels of bbox, converted with rescaling.
  virtual void write(ImageBuffer const& src, BBox2i const& bbox) = 0;
  virtual void flush() {}

  /// The driver registered for filename's extension opens it / creates it.
  static std::unique_ptr<DiskImageResource> open(std::string const& filename);
  static std::unique_ptr<DiskImageResource> create(std::string const& filename,
                                                   ImageFormat const& format,
                                                   ImageWriteOptions const& options = {});
  /// Registers (or replaces) the driver for extension (".png" or "png", any case).
  static void register_file_type(std::string const& extension, OpenFn open_fn, CreateFn create_fn);
  static bool has_file_type(std::string const& extension);

protected:
  explicit DiskImageResource(std::string filename) : m_filename(std::move(filename)) {}
  ImageFormat m_format;
  std::string m_filename;
};

} // namespace vw

#endif // VW_FILEIO_DISKIMAGERESOURCE_H
