// DiskImageResourceTIFF: TIFF and BigTIFF files through libtiff, read and written block by
// block (strips or tiles).
//
// Reading: strips or tiles, pixel-interleaved or planar; 1/2/4-bit gray and palette
// (expanded to 8-bit gray / RGB), 8/16/32/64-bit signed and unsigned integers, 32/64-bit
// floats; MINISWHITE integer samples are inverted to MINISBLACK; any compression the
// system libtiff decodes (JPEG YCbCr is read as RGB); either byte order. 1 sample is gray, 2 gray+alpha (unless
// EXTRASAMPLES marks the second sample unspecified), 3 (photometric RGB) RGB, 4 RGBA when
// EXTRASAMPLES says alpha or the photometric is RGB; any other layout is VW_PIXEL_SCALAR
// with planes = samples. Only the first image of a multi-page file is read; a strip or tile
// with neither offset nor byte count (GDAL's sparse files) reads as zeros. read(bbox)
// decodes only the strips/tiles that meet bbox, and may run on several threads at once: the
// resource keeps a small pool of libtiff handles so concurrent reads decode in parallel.
//
// Writing: any channel type; gray, gray+alpha (associated alpha), RGB, RGBA, and scalar with
// any number of planes (one TIFF sample per plane, planar). Strips of block_size.y() rows,
// or with ImageWriteOptions::tiled tiles of block_size (multiples of 16); compression
// "none" (default), "lzw", "deflate" (compression_level) or "packbits", with the horizontal
// (integer) or floating-point predictor for LZW and deflate. BigTIFF is chosen when the data
// may not fit in 4 GB, or forced with set_bigtiff(true).
//
// When the file appears: write() takes any block-aligned region (blocks of
// block_write_size(), in any order); the data goes to a temporary file in the destination's
// folder. flush() finishes the file and renames it into place, and only once every block
// has been written (IOErr naming the missing count otherwise; the resource stays usable).
// Destroying a resource that was not flushed successfully removes the temporary: the
// destination is complete or untouched. write_image() calls write() then flush().
#ifndef VW_FILEIO_DISKIMAGERESOURCETIFF_H
#define VW_FILEIO_DISKIMAGERESOURCETIFF_H

#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/DriverResource.h>
#include <vw/FileIO/MemorySource.h>

#include <memory>
#include <string>
#include <vector>

namespace vw {

namespace tiff {
class Reader;  // TIFFDriver.h
class Writer;
} // namespace tiff

/// The GeoTIFF georeferencing tags of a file, as raw tag values (a cartography module
/// interprets them): the model tiepoints (33922, 6 doubles per point), pixel scale (33550,
/// 3 doubles), model transformation (34264, 16 doubles), the GeoKey directory (34735: a
/// header of 4 shorts and 4 shorts per key) and its double (34736) and ASCII (34737)
/// parameters. Empty vectors / string: the tag is absent.
struct GeoTIFFTags {
  std::vector<double> model_tiepoint, model_pixel_scale, model_transformation;
  std::vector<uint16> geo_key_directory;
  std::vector<double> geo_double_params;
  std::string geo_ascii_params;
  bool empty() const {
    return model_tiepoint.empty() && model_pixel_scale.empty() && model_transformation.empty() &&
           geo_key_directory.empty() && geo_double_params.empty() && geo_ascii_params.empty();
  }
  bool operator==(GeoTIFFTags const&) const = default;
};

class DiskImageResourceTIFF : public detail::DriverResource<DiskImageResourceTIFF> {
public:
  /// The largest image, in pixels, a TIFF header may declare.
  static constexpr uint64 max_pixels = uint64(1) << 40;
  /// The most samples per pixel a file may declare.
  static constexpr int32 max_samples = 1024;
  /// The largest decoded strip or tile (and libtiff's largest single allocation).
  static constexpr uint64 max_block_bytes = uint64(1) << 30;

  /// Opens an existing TIFF file and reads its first directory (IOErr if it is not a TIFF
  /// this driver reads).
  explicit DiskImageResourceTIFF(std::string const& filename);
  /// The same from a TIFF file's bytes in memory (kept by the resource), named source.name().
  explicit DiskImageResourceTIFF(MemorySource const& source);
  /// Prepares a new TIFF file of `format` laid out and compressed as `options` say
  /// (ArgumentErr for what TIFF or this driver cannot do). Nothing is written until write().
  DiskImageResourceTIFF(std::string const& filename, ImageFormat const& format,
                        ImageWriteOptions const& options = {});
  ~DiskImageResourceTIFF() override;

  /// Tile size, or the full width by whole strips (several when strips are under 64 KB).
  Vector2i native_block_size() const override;
  /// Tile size, or the full width by the strip height.
  Vector2i block_write_size() const override;

  /// The pixels of bbox, decoded from the strips/tiles it meets, converted into dst.
  void read(ImageBuffer const& dst, BBox2i const& bbox) const override;
  /// Encodes the blocks covering bbox, which must be aligned to the block_write_size()
  /// grid (its far edges on the grid or at the image's edges). ArgumentErr otherwise;
  /// IOErr if writing fails, after which the resource is dead and no file appears.
  void write(ImageBuffer const& src, BBox2i const& bbox) override;
  /// Completes and commits the file once every block has been written (see above).
  void flush() override;
  /// True for deflate-compressed integer files: their blocks are compressed in parallel.
  bool concurrent_writes() const override;

  /// Forces BigTIFF (true) or lets the size decide (false, the default). ArgumentErr after
  /// the first write() or on a resource opened for reading.
  void set_bigtiff(bool force);
  bool is_tiled() const;

  /// nodata is GDAL's GDAL_NODATA tag (42113, ASCII): read at open (IOErr if it is not a
  /// number), written with the file. ArgumentErr after the first write().
  void set_nodata_write(double value) override;

  /// The GeoTIFF tags read from the file (IOErr at open when the GeoKey directory is
  /// truncated or a tag has the wrong length), or those set for writing.
  GeoTIFFTags const& geotiff_tags() const;
  /// Tags to write with a new file (ArgumentErr after the first write(), on a resource
  /// opened for reading, or for a malformed GeoKey directory).
  void set_geotiff_tags(GeoTIFFTags const& tags);

private:
  std::unique_ptr<tiff::Reader> m_reader;  // one of the two is set
  std::unique_ptr<tiff::Writer> m_writer;
};

} // namespace vw

#endif // VW_FILEIO_DISKIMAGERESOURCETIFF_H
