// DiskImageResourcePDS: PDS3 (Planetary Data System) images, through our own label parser
// (PDSLabel). Reads attached labels (the label at the start of the .img, the IMAGE object
// found through ^IMAGE = record, ^IMAGE = n <BYTES> or ^IMAGE = ("file", record)) and
// detached ones (opening a .lbl reads the file it points at; opening a .img that holds no
// label reads the .lbl/.LBL next to it). Sample types: unsigned and signed integers of 8, 16,
// 32 and 64 bits and IEEE reals of 32 and 64 bits, MSB or LSB (UNSIGNED_INTEGER, MSB_/LSB_,
// SUN_/MAC_/PC_ and VAX_ integer names, IEEE_REAL, PC_REAL; VAX reals are refused); band
// storage BAND_SEQUENTIAL, LINE_INTERLEAVED or SAMPLE_INTERLEAVED; LINE_PREFIX_BYTES and
// LINE_SUFFIX_BYTES around each line record: one line of one band when band sequential, one
// line of all bands when line or sample interleaved (GDAL reads prefixes the same way).
//
// PDS images are data: one band is exposed as VW_PIXEL_GRAY, any other count as
// VW_PIXEL_SCALAR with planes = bands (a label cannot say that three bands are RGB). OFFSET,
// SCALING_FACTOR and MISSING_CONSTANT are exposed, not applied.
//
// Writes attached-label BAND_SEQUENTIAL files (LSB by default, MSB on request), one band per
// channel and plane, atomically; writes go in bands of full-width rows, in any order.
//
// From memory (DiskImageResourcePDS(MemorySource)): an attached label and its image in the
// bytes, with the same checks and messages (naming the source). A .lbl in memory may point
// only at itself (^IMAGE = ("<its own name>", record)): it has no folder to find another file in.
#ifndef VW_FILEIO_DISKIMAGERESOURCEPDS_H
#define VW_FILEIO_DISKIMAGERESOURCEPDS_H

#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/MemorySource.h>
#include <vw/FileIO/PDSLabel.h>
#include <vw/FileIO/UniqueFd.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vw {

class AtomicFileWriter;

class DiskImageResourcePDS : public DiskImageResource {
public:
  enum class BandStorage { BandSequential, LineInterleaved, SampleInterleaved };
  static constexpr int32 max_bands = 1 << 16;

  /// Opens a PDS image (.img with its label inside or beside it, or a .lbl) and checks the
  /// label against the data file's size. IOErr naming the file and the key on any problem.
  explicit DiskImageResourcePDS(std::string const& filename);
  /// The same from a PDS file's bytes in memory (kept by the resource, or borrowed as the
  /// MemorySource says), named source.name(); the label must be in the bytes.
  explicit DiskImageResourcePDS(MemorySource const& source);
  /// Prepares a new PDS file holding format.planes * channels bands of format's channel
  /// type. Nothing is visible at filename until every row has been written.
  DiskImageResourcePDS(std::string const& filename, ImageFormat const& format,
                       ImageWriteOptions const& options = {});
  ~DiskImageResourcePDS() override;

  /// Full-width bands of (up to) 256 rows.
  Vector2i native_block_size() const override;
  Vector2i block_write_size() const override { return native_block_size(); }

  /// Reads just the lines of bbox (pread, or copies from memory: several threads may read at
  /// once).
  void read(ImageBuffer const& dst, BBox2i const& bbox) const override;
  /// bbox must span whole rows not written before; the file is committed once all rows are.
  void write(ImageBuffer const& src, BBox2i const& bbox) override;

  /// The parsed label (empty for a file being written).
  PDSLabel const& label() const { return m_label; }
  /// The file holding the pixels (the label's file for attached labels).
  std::string const& data_filename() const { return m_data_filename; }
  /// The byte offset of the image in data_filename().
  uint64 image_offset() const { return m_offset; }
  BandStorage band_storage() const { return m_storage; }
  int32 bands() const { return m_bands; }
  bool big_endian() const { return m_big_endian; }
  /// IMAGE.OFFSET, IMAGE.SCALING_FACTOR and IMAGE.MISSING_CONSTANT (a radix constant of a real
  /// image is read as the bit pattern of the real); not applied to the pixels.
  std::optional<double> offset() const { return m_value_offset; }
  std::optional<double> scaling_factor() const { return m_scaling_factor; }
  std::optional<double> missing_constant() const { return m_missing_constant; }

  /// For a file being created, before the first write(): MSB (true) or LSB samples.
  void set_big_endian(bool big);

  /// True when filename is a PDS label or has one: it starts with PDS_VERSION_ID (or the
  /// ODL/SFDU forms), or is a .lbl, or a .lbl lies beside it. Never throws.
  static bool has_label(std::string const& filename);

  static std::unique_ptr<DiskImageResource> construct_open(std::string const& filename);
  static std::unique_ptr<DiskImageResource> construct_open_memory(MemorySource const& source);
  static std::unique_ptr<DiskImageResource> construct_create(std::string const& filename,
                                                             ImageFormat const& format,
                                                             ImageWriteOptions const& options = {});

private:
  void open_label(std::string const& filename);
  void locate_image(int64 file_size);
  void read_image_object();
  void read_rows(unsigned char* out, BBox2i const& bbox) const;
  void write_header();

  PDSLabel m_label;
  std::string m_label_filename, m_data_filename;
  detail::UniqueFd m_fd;
  std::optional<MemorySource> m_memory;  // the bytes read from, when not a file
  uint64 m_offset = 0;
  BandStorage m_storage = BandStorage::BandSequential;
  int32 m_bands = 1;
  int64 m_prefix = 0, m_suffix = 0;
  bool m_big_endian = false;
  std::optional<double> m_value_offset, m_scaling_factor, m_missing_constant;

  // Writing.
  std::unique_ptr<AtomicFileWriter> m_out;
  std::vector<bool> m_rows_written;
  int64 m_rows_left = 0;
  bool m_header_written = false;
};

} // namespace vw

#endif // VW_FILEIO_DISKIMAGERESOURCEPDS_H
