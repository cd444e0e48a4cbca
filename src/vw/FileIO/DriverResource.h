// What the file drivers' classes share, as bases between DiskImageResource and a driver:
//   DriverResource<Driver>     the three factory functions the driver registry calls
//                              (construct_open, construct_open_memory, construct_create),
//                              each making a Driver with its constructor of those arguments;
//   RowStreamResource<Driver>  for the drivers that encode a stream of whole rows, top to
//                              bottom (PNG, JPEG): write_image's bands of stream_rows rows,
//                              the check each band write() gets, and the bytes a resource
//                              opened from memory keeps.
#ifndef VW_FILEIO_DRIVERRESOURCE_H
#define VW_FILEIO_DRIVERRESOURCE_H

#include <vw/Core/Exception.h>
#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/MemorySource.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <utility>

namespace vw::detail {

template <class Driver> class DriverResource : public DiskImageResource {
public:
  static std::unique_ptr<DiskImageResource> construct_open(std::string const& filename) {
    return std::make_unique<Driver>(filename);
  }
  static std::unique_ptr<DiskImageResource> construct_open_memory(MemorySource const& source) {
    return std::make_unique<Driver>(source);
  }
  static std::unique_ptr<DiskImageResource> construct_create(std::string const& filename,
                                                             ImageFormat const& format,
                                                             ImageWriteOptions const& options = {}) {
    return std::make_unique<Driver>(filename, format, options);
  }

protected:
  using DiskImageResource::DiskImageResource;
};

template <class Driver> class RowStreamResource : public DriverResource<Driver> {
public:
  /// Bands of stream_rows whole rows, taken in order: write_image streams into the file.
  Vector2i block_write_size() const override {
    return Vector2i(this->cols(), std::min(this->rows(), stream_rows));
  }
  bool sequential_writes() const override { return true; }
  /// The rows of the bands write_image hands over.
  static constexpr int32 stream_rows = 64;

protected:
  /// A resource of the file `filename`, or (with source) of the file's bytes in memory.
  explicit RowStreamResource(std::string filename) : DriverResource<Driver>(std::move(filename)) {}
  explicit RowStreamResource(MemorySource const& source)
      : DriverResource<Driver>(source.name()), m_memory(source) {}

  /// ArgumentErr, naming the file of format `what` ("PNG"), unless bbox is whole rows that
  /// start at `next_row` (the row after the last band written) or at 0 (the file anew), and
  /// src holds exactly bbox's pixels.
  void check_band(char const* what, ImageBuffer const& src, BBox2i const& bbox, int32 next_row) const {
    if (bbox.min()(0) != 0 || bbox.width() != this->cols() || bbox.height() <= 0 || bbox.max()(1) > this->rows() ||
        (bbox.min()(1) != next_row && bbox.min()(1) != 0))
      vw_throw(ArgumentErr() << what << " file \"" << this->m_filename << "\": rows are written whole and in order, "
                             << "top to bottom (next row " << next_row << ", not " << bbox.min()(1) << ")");
    if (src.cols() != bbox.width() || src.rows() != bbox.height() || src.planes() != this->planes())
      vw_throw(ArgumentErr() << what << " file \"" << this->m_filename << "\": source is " << src.cols() << "x"
                             << src.rows() << "x" << src.planes() << " for a " << bbox.width() << "x"
                             << bbox.height() << " region");
  }

  std::optional<MemorySource> m_memory;  // the bytes read from, when not a file
};

} // namespace vw::detail

#endif // VW_FILEIO_DRIVERRESOURCE_H
