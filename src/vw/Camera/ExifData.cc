// The EXIF parser: TIFF IFDs over a byte source, and the JPEG / TIFF file readers.
#include <vw/Camera/ExifData.h>

#include <vw/Core/Exception.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

namespace vw {
namespace camera {

char const* exif_ifd_name(ExifIfd ifd) {
  switch (ifd) {
    case ExifIfd::Primary: return "IFD0";
    case ExifIfd::Thumbnail: return "IFD1";
    case ExifIfd::Exif: return "Exif";
    case ExifIfd::Gps: return "GPS";
    case ExifIfd::Interop: return "Interop";
  }
  return "?";
}

std::size_t exif_type_size(uint16_t type) {
  static constexpr std::size_t sizes[] = {0, 1, 1, 2, 4, 8, 1, 1, 2, 4, 8, 4, 8, 4};
  return type < sizeof(sizes) / sizeof(sizes[0]) ? sizes[type] : 0;
}

// ---------------------------------------------------------------------------- ExifValue

uint64 ExifValue::uint_at(std::size_t offset, std::size_t n) const {
  uint64 v = 0;
  for (std::size_t k = 0; k < n; ++k) {
    uint8_t const b = m_bytes[offset + (m_big_endian ? k : n - 1 - k)];
    v = (v << 8) | b;
  }
  return v;
}

double ExifValue::number(uint32_t i) const {
  if (m_type == ExifType::Ascii) vw_throw(ArgumentErr() << "EXIF value: an Ascii value is not a number");
  if (i >= m_count) vw_throw(ArgumentErr() << "EXIF value: component " << i << " of " << m_count);
  std::size_t const s = exif_type_size(uint16_t(m_type)), at = std::size_t(i) * s;
  switch (m_type) {
    case ExifType::Byte:
    case ExifType::Undefined: return double(m_bytes[at]);
    case ExifType::SByte: return double(int8_t(m_bytes[at]));
    case ExifType::Short: return double(uint_at(at, 2));
    case ExifType::SShort: return double(int16_t(uint16_t(uint_at(at, 2))));
    case ExifType::Long:
    case ExifType::Ifd: return double(uint_at(at, 4));
    case ExifType::SLong: return double(int32_t(uint32_t(uint_at(at, 4))));
    case ExifType::Rational:
    case ExifType::SRational: {
      auto const [num, den] = rational(i);
      return den == 0 ? std::numeric_limits<double>::quiet_NaN() : double(num) / double(den);
    }
    case ExifType::Float: {
      uint32_t const bits = uint32_t(uint_at(at, 4));
      float f;
      std::memcpy(&f, &bits, 4);
      return double(f);
    }
    case ExifType::Double: {
      uint64 const bits = uint_at(at, 8);
      double d;
      std::memcpy(&d, &bits, 8);
      return d;
    }
    case ExifType::Ascii: break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::pair<int64, int64> ExifValue::rational(uint32_t i) const {
  if (m_type != ExifType::Rational && m_type != ExifType::SRational)
    vw_throw(ArgumentErr() << "EXIF value: not a rational (type " << int(m_type) << ")");
  if (i >= m_count) vw_throw(ArgumentErr() << "EXIF value: component " << i << " of " << m_count);
  std::size_t const at = std::size_t(i) * 8;
  uint32_t const n = uint32_t(uint_at(at, 4)), d = uint32_t(uint_at(at + 4, 4));
  if (m_type == ExifType::SRational) return {int64(int32_t(n)), int64(int32_t(d))};
  return {int64(n), int64(d)};
}

std::string ExifValue::text() const {
  std::string s(m_bytes.begin(), m_bytes.end());
  if (auto const nul = s.find('\0'); nul != std::string::npos) s.erase(nul);
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// ---------------------------------------------------------------------------- parsing

namespace {

class MemorySource final : public ExifByteSource {
public:
  MemorySource(uint8_t const* data, std::size_t size) : m_data(data), m_size(size) {}
  uint64 size() const override { return m_size; }
  void read(uint64 offset, std::size_t n, uint8_t* out) const override {
    if (n) std::memcpy(out, m_data + offset, n);
  }

private:
  uint8_t const* m_data;
  std::size_t m_size;
};

struct FileCloser {
  void operator()(std::FILE* fp) const { std::fclose(fp); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

class FileSource final : public ExifByteSource {
public:
  FileSource(std::FILE* fp, uint64 base, uint64 size, std::string const& name)
      : m_fp(fp), m_base(base), m_size(size), m_name(name) {}
  uint64 size() const override { return m_size; }
  void read(uint64 offset, std::size_t n, uint8_t* out) const override {
    if (std::fseek(m_fp, long(m_base + offset), SEEK_SET) != 0 || std::fread(out, 1, n, m_fp) != n)
      vw_throw(IOErr() << "EXIF: cannot read " << n << " bytes at offset " << m_base + offset << " of \"" << m_name
                       << "\"");
  }

private:
  std::FILE* m_fp;
  uint64 m_base, m_size;
  std::string m_name;
};

} // namespace

/// One parse of one block (see the robustness rules in ExifData.h).
class ExifParser {
public:
  ExifParser(ExifByteSource const& src, std::string const& what, ExifData& out)
      : m_src(src), m_what(what), m_out(out) {}

  void run() {
    uint64 const size = m_src.size();
    if (size < 8) fail("the block is " + std::to_string(size) + " bytes, too short for a TIFF header");
    uint8_t h[8];
    m_src.read(0, 8, h);
    if (h[0] == 'I' && h[1] == 'I') m_big = false;
    else if (h[0] == 'M' && h[1] == 'M') m_big = true;
    else fail("no TIFF byte-order mark (II or MM) at the start of the block");
    m_out.m_big_endian = m_big;
    uint16_t const magic = u16(h + 2);
    if (magic == 43) fail("BigTIFF is not supported");
    if (magic != 42) fail("the TIFF magic number is " + std::to_string(magic) + ", not 42");
    uint32_t const ifd0 = u32(h + 4);
    uint32_t next = 0;
    if (!read_ifd(ifd0, ExifIfd::Primary, &next, true)) return;
    if (next != 0) read_ifd(next, ExifIfd::Thumbnail, nullptr, false);  // further IFDs (TIFF pages) are not read
  }

private:
  [[noreturn]] void fail(std::string const& why) const {
    vw_throw(IOErr() << "malformed EXIF data in \"" << m_what << "\": " << why);
  }
  void warn(std::string const& why) { m_out.m_warnings.push_back(why); }

  uint16_t u16(uint8_t const* p) const { return m_big ? uint16_t(p[0] << 8 | p[1]) : uint16_t(p[1] << 8 | p[0]); }
  uint32_t u32(uint8_t const* p) const {
    return m_big ? uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]
                 : uint32_t(p[3]) << 24 | uint32_t(p[2]) << 16 | uint32_t(p[1]) << 8 | p[0];
  }

  /// Reads the IFD at `offset` as `kind`, then the sub-IFDs it points to. A problem with it is
  /// an IOErr when `required` (IFD0), else a warning and nothing read. Returns whether it was read.
  bool read_ifd(uint64 offset, ExifIfd kind, uint32_t* next, bool required) {
    std::string const name = exif_ifd_name(kind);
    auto problem = [&](std::string const& why) {
      if (required) fail(name + " " + why);
      warn(name + " skipped: " + why);
      return false;
    };
    uint64 const size = m_src.size();
    if (!m_visited.insert(offset).second)
      return problem("at offset " + std::to_string(offset) + " was already read (a loop of IFD pointers)");
    if (offset < 8 || offset + 2 > size)
      return problem("offset " + std::to_string(offset) + " is outside the " + std::to_string(size) + "-byte block");
    uint8_t nb[2];
    m_src.read(offset, 2, nb);
    uint64 const n = u16(nb);
    if (n > ExifData::max_ifd_entries)
      return problem("has " + std::to_string(n) + " entries (at most " + std::to_string(ExifData::max_ifd_entries) +
                     " accepted)");
    uint64 const table = offset + 2, table_bytes = 12 * n + (next ? 4 : 0);
    if (table + table_bytes > size)
      return problem("at offset " + std::to_string(offset) + " has " + std::to_string(n) +
                     " entries, which do not fit in the " + std::to_string(size) + "-byte block");
    std::vector<uint8_t> t(static_cast<std::size_t>(table_bytes));
    m_src.read(table, t.size(), t.data());
    if (next) *next = u32(t.data() + 12 * n);
    std::vector<std::pair<ExifIfd, uint32_t>> subs;
    for (uint64 k = 0; k < n; ++k) {
      uint8_t const* e = t.data() + 12 * k;
      uint16_t const tag = u16(e), type = u16(e + 2);
      uint32_t const count = u32(e + 4);
      if (auto sub = sub_ifd(kind, tag)) {
        if ((type == uint16_t(ExifType::Long) || type == uint16_t(ExifType::Ifd)) && count == 1)
          subs.push_back({*sub, u32(e + 8)});
        else
          warn(name + " tag 0x" + hex(tag) + ": an IFD pointer of type " + std::to_string(type) + " and count " +
               std::to_string(count) + " ignored");
        continue;
      }
      read_entry(kind, name, e, tag, type, count);
    }
    for (auto const& [sub, at] : subs) {
      if (sub == ExifIfd::Exif) m_out.m_has_exif_ifd = read_ifd(at, sub, nullptr, false) || m_out.m_has_exif_ifd;
      else read_ifd(at, sub, nullptr, false);
    }
    return true;
  }

  void read_entry(ExifIfd kind, std::string const& name, uint8_t const* e, uint16_t tag, uint16_t type,
                  uint32_t count) {
    std::string const where = name + " tag 0x" + hex(tag);
    std::size_t const s = exif_type_size(type);
    if (s == 0) return warn(where + " skipped: unknown type " + std::to_string(type));
    if (m_out.m_entries.size() >= ExifData::max_total_entries)
      return warn(where + " skipped: more than " + std::to_string(ExifData::max_total_entries) + " entries");
    uint64 const bytes = uint64(count) * s;  // at most 2^32 * 8: no overflow in 64 bits
    if (bytes > ExifData::max_value_bytes)
      return warn(where + " skipped: a value of " + std::to_string(bytes) + " bytes");
    std::vector<uint8_t> v(static_cast<std::size_t>(bytes));
    if (bytes <= 4) {
      if (!v.empty()) std::memcpy(v.data(), e + 8, v.size());
    } else {
      uint64 const at = u32(e + 8);
      if (at + bytes > m_src.size())
        return warn(where + " skipped: its " + std::to_string(bytes) + "-byte value at offset " + std::to_string(at) +
                    " is outside the " + std::to_string(m_src.size()) + "-byte block");
      m_src.read(at, v.size(), v.data());
    }
    auto const [it, fresh] = m_out.m_entries.try_emplace({kind, tag}, ExifType(type), count, m_big, std::move(v));
    if (!fresh) warn(where + ": repeated, the first kept");
  }

  /// The IFD that `tag` points to from an IFD of `kind`, if it is a pointer there.
  static std::optional<ExifIfd> sub_ifd(ExifIfd kind, uint16_t tag) {
    if (kind == ExifIfd::Primary && tag == 0x8769) return ExifIfd::Exif;
    if (kind == ExifIfd::Primary && tag == 0x8825) return ExifIfd::Gps;
    if (kind == ExifIfd::Exif && tag == 0xA005) return ExifIfd::Interop;
    return std::nullopt;
  }
  static std::string hex(uint16_t v) {
    char b[8];
    std::snprintf(b, sizeof b, "%04X", unsigned(v));
    return b;
  }

  ExifByteSource const& m_src;
  std::string const& m_what;
  ExifData& m_out;
  bool m_big = false;
  std::set<uint64> m_visited;
};

void ExifData::clear() {
  m_entries.clear();
  m_warnings.clear();
  m_big_endian = m_has_exif_ifd = false;
}

void ExifData::parse(ExifByteSource const& source, std::string const& what) {
  clear();
  try {
    ExifParser(source, what, *this).run();
  } catch (...) {
    clear();  // nothing half-read survives an error
    throw;
  }
}

void ExifData::parse(uint8_t const* data, std::size_t size, std::string const& what) {
  parse(MemorySource(data, size), what);
}

ExifValue const* ExifData::find(ExifIfd ifd, uint16_t tag) const {
  auto const it = m_entries.find({ifd, tag});
  return it == m_entries.end() ? nullptr : &it->second;
}

ExifValue const* ExifData::find(uint16_t tag) const {
  for (ExifIfd ifd : {ExifIfd::Exif, ExifIfd::Primary, ExifIfd::Interop, ExifIfd::Gps})
    if (ExifValue const* v = find(ifd, tag)) return v;
  return nullptr;
}

// ---------------------------------------------------------------------------- files

namespace {

/// Walks the marker segments of a JPEG from after its SOI to the first APP1 "Exif" segment;
/// parses it into data. False when the header ends (SOS, EOI, end of file) without one.
bool read_jpeg_exif(std::FILE* fp, uint64 file_size, std::string const& name, ExifData& data) {
  auto fail = [&](uint64 at, std::string const& why) {
    vw_throw(IOErr() << "malformed JPEG \"" << name << "\": " << why << " at offset " << at);
  };
  uint64 pos = 2;  // after SOI
  for (;;) {
    int c = std::fgetc(fp);
    if (c == EOF) return false;
    if (c != 0xFF) fail(pos, "no marker where one should start");
    ++pos;
    while ((c = std::fgetc(fp)) == 0xFF) ++pos;  // fill bytes
    if (c == EOF) return false;
    ++pos;
    int const marker = c;
    if (marker == 0xD9 || marker == 0xDA) return false;  // EOI, or SOS: the metadata is over
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) continue;  // no length
    if (marker == 0x00) fail(pos - 1, "a stuffed 0xFF00 in the header");
    uint8_t lb[2];
    if (std::fread(lb, 1, 2, fp) != 2) fail(pos, "the file ends in a segment length");
    uint64 const len = uint64(lb[0]) << 8 | lb[1];
    if (len < 2) fail(pos, "a segment length of " + std::to_string(len));
    uint64 const body = len - 2, start = pos + 2;
    if (start + body > file_size)
      fail(pos, "a segment of " + std::to_string(len) + " bytes runs past the end of the " +
                    std::to_string(file_size) + "-byte file");
    if (marker == 0xE1 && body >= 6) {
      std::vector<uint8_t> seg(static_cast<std::size_t>(body));
      if (std::fread(seg.data(), 1, seg.size(), fp) != seg.size()) fail(start, "a short read");
      if (std::memcmp(seg.data(), "Exif\0", 5) == 0) {  // "Exif\0\0" (some writers: "Exif\0\xFF")
        data.parse(seg.data() + 6, seg.size() - 6, name);
        return true;
      }
    } else if (std::fseek(fp, long(start + body), SEEK_SET) != 0) {
      fail(start, "cannot seek");
    }
    pos = start + body;
  }
}

} // namespace

namespace {

// The EXIF block of the JPEG or TIFF file open on fp (named filename in messages).
bool read_exif_stream(std::FILE* fp, std::string const& filename, ExifData& data) {
  if (std::fseek(fp, 0, SEEK_END) != 0) vw_throw(IOErr() << "cannot seek in \"" << filename << "\"");
  long const end = std::ftell(fp);
  if (end < 0) vw_throw(IOErr() << "cannot tell the size of \"" << filename << "\"");
  uint64 const size = uint64(end);
  std::rewind(fp);
  uint8_t head[4] = {};
  std::size_t const got = std::fread(head, 1, 4, fp);
  if (std::ferror(fp)) vw_throw(IOErr() << "cannot read \"" << filename << "\"");
  if (got >= 2 && head[0] == 0xFF && head[1] == 0xD8) {
    std::fseek(fp, 2, SEEK_SET);
    return read_jpeg_exif(fp, size, filename, data);
  }
  if (got == 4 && ((head[0] == 'I' && head[1] == 'I' && head[2] == 42 && head[3] == 0) ||
                   (head[0] == 'M' && head[1] == 'M' && head[2] == 0 && head[3] == 42) ||
                   (head[0] == 'I' && head[1] == 'I' && head[2] == 43 && head[3] == 0) ||
                   (head[0] == 'M' && head[1] == 'M' && head[2] == 0 && head[3] == 43))) {
    data.parse(FileSource(fp, 0, size, filename), filename);
    return data.has_exif_ifd();
  }
  return false;  // another format
}

} // namespace

bool read_exif_file(std::string const& filename, ExifData& data) {
  data.clear();
  FilePtr fp(std::fopen(filename.c_str(), "rb"));
  if (!fp) vw_throw(IOErr() << "cannot open \"" << filename << "\" to read its EXIF data");
  return read_exif_stream(fp.get(), filename, data);
}

bool read_exif_bytes(void const* bytes, std::size_t size, std::string const& name, ExifData& data) {
  data.clear();
  // The same reader as for a file, over a stream on the bytes (an empty one reads as empty).
  static unsigned char none = 0;
  FilePtr fp(::fmemopen(size ? const_cast<void*>(bytes) : &none, size, "rb"));
  if (!fp) vw_throw(IOErr() << "cannot open \"" << name << "\" in memory to read its EXIF data");
  return read_exif_stream(fp.get(), name, data);
}

} // namespace camera
} // namespace vw
