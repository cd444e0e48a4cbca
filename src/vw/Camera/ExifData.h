// The tags of an EXIF block, parsed from its TIFF 6.0 structure (guide section 7.4.2): a
// byte-order mark ("II" little-endian, "MM" big-endian), the number 42, and a chain of Image
// File Directories (IFDs) of 12-byte entries (tag, type, count, value or offset to it).
// Tags live in five IFDs: IFD0 (the primary image: Make, Model, DateTime), IFD1 (the
// thumbnail), the Exif IFD (exposure: FNumber, ExposureTime, ISOSpeedRatings, ...) that IFD0
// points to with tag 0x8769, the GPS IFD (0x8825) and the Interoperability IFD that the Exif
// IFD points to (0xA005). Most users want ExifView (<vw/Camera/Exif.h>); ExifData is the
// generic store underneath:
//
//   ExifData exif;
//   if (read_exif_file("photo.jpg", exif))
//     if (ExifValue const* v = exif.find(0x829D))   // FNumber
//       double n = v->number();
//
// Robustness (the input is untrusted): every offset and count is checked against the block in
// 64-bit arithmetic before anything is read, an IFD is read at most once (loops in the IFD0 ->
// IFD1 chain or through the sub-IFD pointers are cut), IFDs hold at most 1000 entries, a value
// at most 1 MiB, a block at most 10000 entries. What breaks the block as a whole is an error,
// vw::IOErr naming the file and the reason: no TIFF header, an IFD0 outside the block or whose
// entry table does not fit (and, in a JPEG, a malformed marker segment). What breaks one entry
// or one sub-IFD (a value outside the block, an unknown type, a sub-IFD pointer outside the
// block or to an IFD already read, a sub-IFD that does not fit) skips just that entry or
// sub-IFD, and warnings() says what was skipped and why: a camera's garbled maker data must not
// hide the exposure tags next to it.
#ifndef VW_CAMERA_EXIFDATA_H
#define VW_CAMERA_EXIFDATA_H

#include <vw/FundamentalTypes.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace vw {
namespace camera {

/// The IFD a tag was found in.
enum class ExifIfd : uint8_t { Primary, Thumbnail, Exif, Gps, Interop };
/// "IFD0", "IFD1", "Exif", "GPS", "Interop".
char const* exif_ifd_name(ExifIfd ifd);

/// The TIFF field types (TIFF 6.0 section 2; 13 is the IFD type of TIFF technical note 1).
enum class ExifType : uint16_t {
  Byte = 1, Ascii, Short, Long, Rational, SByte, Undefined, SShort, SLong, SRational, Float, Double, Ifd
};
/// Bytes per component of a type, 0 for a type that does not exist.
std::size_t exif_type_size(uint16_t type);

/// The value of one entry: `count` components of `type`, kept as the raw bytes of the file.
class ExifValue {
public:
  ExifValue() = default;
  ExifValue(ExifType type, uint32_t count, bool big_endian, std::vector<uint8_t> bytes)
      : m_type(type), m_count(count), m_big_endian(big_endian), m_bytes(std::move(bytes)) {}

  ExifType type() const { return m_type; }
  uint32_t count() const { return m_count; }
  /// True for the integer, rational and floating types (and Byte / Undefined, read as bytes).
  bool is_numeric() const { return m_type != ExifType::Ascii; }
  /// Component i as a double (a rational as num / den: NaN when den is 0). ArgumentErr for an
  /// Ascii value or i >= count().
  double number(uint32_t i = 0) const;
  /// Component i of a Rational or SRational as (numerator, denominator); ArgumentErr otherwise.
  std::pair<int64, int64> rational(uint32_t i = 0) const;
  /// The text of an Ascii (or Undefined) value: its bytes up to the first NUL, trailing spaces
  /// removed.
  std::string text() const;
  /// The bytes as stored in the file (in its byte order).
  std::vector<uint8_t> const& bytes() const { return m_bytes; }

private:
  uint64 uint_at(std::size_t offset, std::size_t n) const;

  ExifType m_type = ExifType::Undefined;
  uint32_t m_count = 0;
  bool m_big_endian = false;
  std::vector<uint8_t> m_bytes;
};

/// Random access to the bytes of an EXIF block: memory, or a file read on demand (the IFDs of
/// a TIFF file may be anywhere in it). read() is only called within [0, size()).
class ExifByteSource {
public:
  virtual ~ExifByteSource() = default;
  virtual uint64 size() const = 0;
  virtual void read(uint64 offset, std::size_t n, uint8_t* out) const = 0;
};

class ExifData {
public:
  static constexpr std::size_t max_ifd_entries = 1000;
  static constexpr std::size_t max_total_entries = 10000;
  static constexpr std::size_t max_value_bytes = std::size_t(1) << 20;

  /// Parses a TIFF-structured block (what follows "Exif\0\0" in a JPEG's APP1 segment, or a
  /// whole TIFF file) of `size` bytes, replacing what was held. `what` names the source in
  /// error messages. IOErr when the block as a whole is malformed (see the header comment).
  void parse(uint8_t const* data, std::size_t size, std::string const& what);
  void parse(ExifByteSource const& source, std::string const& what);

  /// The value of `tag` in `ifd`, or nullptr.
  ExifValue const* find(ExifIfd ifd, uint16_t tag) const;
  /// The value of `tag` from the first of the Exif IFD, IFD0, the Interop and GPS IFDs that
  /// holds it (never IFD1: it describes the thumbnail), or nullptr.
  ExifValue const* find(uint16_t tag) const;

  std::map<std::pair<ExifIfd, uint16_t>, ExifValue> const& entries() const { return m_entries; }
  /// Whether the block has an Exif IFD (the EXIF tags proper, beyond the TIFF ones).
  bool has_exif_ifd() const { return m_has_exif_ifd; }
  bool big_endian() const { return m_big_endian; }
  bool empty() const { return m_entries.empty(); }
  /// What was skipped while parsing, and why (one line each).
  std::vector<std::string> const& warnings() const { return m_warnings; }
  void clear();

private:
  friend class ExifParser;
  std::map<std::pair<ExifIfd, uint16_t>, ExifValue> m_entries;
  std::vector<std::string> m_warnings;
  bool m_big_endian = false;
  bool m_has_exif_ifd = false;
};

/// Reads the EXIF block of a JPEG (its APP1 "Exif" segment) or TIFF file into `data`.
/// Returns false when the file has none: a JPEG without that segment, a TIFF without an Exif
/// IFD (its IFD0 tags are still loaded), a file of another format. IOErr when the file cannot
/// be opened or read, or its EXIF block (or, in a JPEG, the marker segments before it) is
/// malformed as a whole.
bool read_exif_file(std::string const& filename, ExifData& data);
/// The same for a whole JPEG or TIFF file's bytes in memory (size bytes at bytes), named
/// `name` in messages: the same checks, answers and exceptions as for the file.
bool read_exif_bytes(void const* bytes, std::size_t size, std::string const& name, ExifData& data);

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_EXIFDATA_H
