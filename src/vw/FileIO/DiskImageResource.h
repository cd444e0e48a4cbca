// DiskImageResource: an image file on disk, read and written through ImageBuffers, and the
// registry of drivers that open(filename) and create(filename, format) dispatch to by file
// extension (case-insensitive).
#ifndef VW_FILEIO_DISKIMAGERESOURCE_H
#define VW_FILEIO_DISKIMAGERESOURCE_H

#include <vw/FileIO/ImageBuffer.h>
#include <vw/FileIO/MemorySource.h>
#include <vw/FileIO/WriteOptions.h>
#include <vw/Math/BBox.h>
#include <vw/Math/Vector.h>

#include <memory>
#include <optional>
#include <type_traits>
#include <string>

namespace vw {

/// The hints create() takes about a new file (the spec's name for ImageFormat).
using GenericImageFormat = ImageFormat;

class DiskImageResource;

/// What DiskImageResource::open and ::create return: an owning pointer (like unique_ptr:
/// ->, *, get(), release(), reset(), bool) that also hands its resource over to a raw
/// pointer, as the guide writes it (§3.2.2), or to a unique_ptr or shared_ptr:
///
///   DiskImageResource* r = DiskImageResource::open(f);   // the caller owns r: delete r
///   auto r = DiskImageResource::open(f);                 // owning; freed at scope end
class DiskImageResourcePtr {
public:
  DiskImageResourcePtr() = default;
  DiskImageResourcePtr(std::unique_ptr<DiskImageResource> p) : m_ptr(std::move(p)) {}
  DiskImageResource* operator->() const { return m_ptr.get(); }
  DiskImageResource& operator*() const { return *m_ptr; }
  DiskImageResource* get() const { return m_ptr.get(); }
  DiskImageResource* release() { return m_ptr.release(); }
  void reset() { m_ptr.reset(); }
  explicit operator bool() const { return bool(m_ptr); }
  /// Ownership passes to the raw pointer (only from a temporary or std::move).
  operator DiskImageResource*() && { return m_ptr.release(); }
  template <class T>
    requires std::is_base_of_v<std::remove_const_t<T>, DiskImageResource>
  operator std::unique_ptr<T>() && { return std::unique_ptr<T>(m_ptr.release()); }
  template <class T>
    requires std::is_base_of_v<std::remove_const_t<T>, DiskImageResource>
  operator std::shared_ptr<T>() && { return std::shared_ptr<T>(std::move(m_ptr)); }

private:
  std::unique_ptr<DiskImageResource> m_ptr;
};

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
  /// True when write() takes the blocks of block_write_size() (then whole-width bands of
  /// rows) only in order, top to bottom: the first write starts the file, the last completes
  /// it (PNG, JPEG: their encoders stream rows). write_image then computes the bands in
  /// parallel and hands them over in order (ordered_sink), holding only a few in memory.
  virtual bool sequential_writes() const { return false; }

  /// nodata: the value marking invalid pixels. Read from the file where its format carries
  /// one (TIFF's GDAL_NODATA tag, GDAL's band nodata); none by default. Reading into a
  /// masked pixel type marks the pixels whose value channels all equal it invalid.
  virtual bool has_nodata_read() const { return m_nodata_read.has_value(); }
  /// ArgumentErr naming the file when there is none.
  virtual double nodata_read() const;
  /// The value writing a masked image stores in its invalid pixels (and the file records,
  /// where its format can: TIFF, GDAL). Set it before the first write().
  virtual bool has_nodata_write() const { return m_nodata_write.has_value(); }
  virtual double nodata_write() const;
  virtual void set_nodata_write(double value) { m_nodata_write = value; }

  /// Rescaling: whether channel values are mapped range to range (uint8 255 <-> float 1.0)
  /// between the file's channel type and memory's, or keep their numeric value (an int16
  /// elevation of 1234 m reads as 1234.0f; floats written to integers are rounded to nearest
  /// and saturated). A resource starts with default_rescale(); an ImageBuffer's own
  /// `rescale` wins over both for one read or write.
  bool rescale() const { return m_rescale; }
  void set_rescale(bool rescale) { m_rescale = rescale; }
  /// The process-wide default for resources opened or created from now on (true at start).
  static void set_default_rescale(bool rescale);
  static bool default_rescale();

  /// The pixels of bbox into dst (sized bbox.width() x bbox.height() x planes()), converted
  /// to dst's format with rescaling. IOErr when the file cannot be read.
  virtual void read(ImageBuffer const& dst, BBox2i const& bbox) const = 0;
  /// src (sized like bbox) into the pixels of bbox, converted with rescaling.
  virtual void write(ImageBuffer const& src, BBox2i const& bbox) = 0;
  virtual void flush() {}

  /// The driver registered for filename's extension opens it / creates it.
  static DiskImageResourcePtr open(std::string const& filename);
  /// The driver of source.name()'s extension opens the bytes in memory: PNG, JPEG, TIFF,
  /// OpenEXR and PDS (.img, .lbl; never GDAL) read from memory (IOErr naming the source for
  /// any other type).
  static DiskImageResourcePtr open(MemorySource const& source);
  static DiskImageResourcePtr create(std::string const& filename, ImageFormat const& format,
                                     ImageWriteOptions const& options = {});
  /// Registers (or replaces) the driver for extension (".png" or "png", any case).
  static void register_file_type(std::string const& extension, OpenFn open_fn, CreateFn create_fn);
  static bool has_file_type(std::string const& extension);

protected:
  explicit DiskImageResource(std::string filename);
  /// What a driver's read() passes to convert() from the file's pixels into dst, and its
  /// write() from src into the file's.
  ConvertOptions read_conversion(ImageBuffer const& dst) const {
    return ConvertOptions{dst.rescale.value_or(m_rescale), m_nodata_read, {}};
  }
  ConvertOptions write_conversion(ImageBuffer const& src) const {
    return ConvertOptions{src.rescale.value_or(m_rescale), {}, m_nodata_write};
  }
  ImageFormat m_format;
  std::string m_filename;
  std::optional<double> m_nodata_read, m_nodata_write;
  bool m_rescale = true;
};

/// resource.read(dst, bbox), also when dst has one plane of pixels whose channels are the
/// resource's planes (a Vector<T,N> or PixelMask<Vector<T,N>> image of an N-band file):
/// then through a temporary in the file's format.
void read_resource(ImageBuffer const& dst, DiskImageResource const& resource, BBox2i const& bbox);
/// resource.write(src, bbox), also when src has one plane and the resource its channels as
/// planes (as read_resource).
void write_resource(DiskImageResource& resource, ImageBuffer const& src, BBox2i const& bbox);

} // namespace vw

#endif // VW_FILEIO_DISKIMAGERESOURCE_H
