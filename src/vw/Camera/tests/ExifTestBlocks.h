// For the EXIF tests and the fuzz corpus: builds TIFF-structured EXIF blocks (either byte
// order) from IFD descriptions, and wraps them as JPEG or TIFF files.
#ifndef VW_CAMERA_TESTS_EXIFTESTBLOCKS_H
#define VW_CAMERA_TESTS_EXIFTESTBLOCKS_H

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace vw::camera::test {

struct TiffEntry {
  uint16_t tag, type;
  uint32_t count;
  std::vector<uint8_t> value;  // in the block's byte order; placed inline when <= 4 bytes
  int points_to = -1;          // index of the IFD whose offset is the value (a LONG)
  int64_t raw_offset = -1;     // when >= 0: this number is written as the value/offset field
};

struct TiffIfd {
  std::vector<TiffEntry> entries;
  int next = -1;               // index of the next IFD in the chain
  int64_t raw_next = -1;       // when >= 0: written as the next-IFD offset
};

class TiffBlock {
public:
  explicit TiffBlock(bool big_endian) : m_big(big_endian) {}

  std::vector<uint8_t> u16(uint16_t v) const {
    return m_big ? std::vector<uint8_t>{uint8_t(v >> 8), uint8_t(v)} : std::vector<uint8_t>{uint8_t(v), uint8_t(v >> 8)};
  }
  std::vector<uint8_t> u32(uint32_t v) const {
    std::vector<uint8_t> b(4);
    for (int k = 0; k < 4; ++k) b[m_big ? 3 - k : k] = uint8_t(v >> (8 * k));
    return b;
  }
  TiffEntry short_(uint16_t tag, uint16_t v) const { return {tag, 3, 1, u16(v)}; }
  TiffEntry long_(uint16_t tag, uint32_t v) const { return {tag, 4, 1, u32(v)}; }
  TiffEntry rational(uint16_t tag, uint32_t num, uint32_t den, bool is_signed = false) const {
    std::vector<uint8_t> v = u32(num), d = u32(den);
    v.insert(v.end(), d.begin(), d.end());
    return {tag, uint16_t(is_signed ? 10 : 5), 1, v};
  }
  TiffEntry ascii(uint16_t tag, std::string const& s) const {
    std::vector<uint8_t> v(s.begin(), s.end());
    v.push_back(0);
    return {tag, 2, uint32_t(v.size()), v};
  }
  TiffEntry pointer(uint16_t tag, int ifd) const { return {tag, 4, 1, {}, ifd}; }

  /// Header, then the IFD tables in order, then the out-of-line values.
  std::vector<uint8_t> build(std::vector<TiffIfd> const& ifds, uint32_t ifd0_offset_override = 0) const {
    std::vector<uint32_t> at(ifds.size());
    uint32_t pos = 8;
    for (std::size_t i = 0; i < ifds.size(); ++i) {
      at[i] = pos;
      pos += uint32_t(2 + 12 * ifds[i].entries.size() + 4);
    }
    std::vector<uint8_t> out = {uint8_t(m_big ? 'M' : 'I'), uint8_t(m_big ? 'M' : 'I')};
    append(out, u16(42));
    append(out, u32(ifd0_offset_override ? ifd0_offset_override : ifds.empty() ? 0 : at[0]));
    std::vector<uint8_t> values;
    for (std::size_t i = 0; i < ifds.size(); ++i) {
      append(out, u16(uint16_t(ifds[i].entries.size())));
      for (TiffEntry const& e : ifds[i].entries) {
        append(out, u16(e.tag));
        append(out, u16(e.type));
        append(out, u32(e.count));
        if (e.raw_offset >= 0) {
          append(out, u32(uint32_t(e.raw_offset)));
        } else if (e.points_to >= 0) {
          append(out, u32(at[std::size_t(e.points_to)]));
        } else if (e.value.size() <= 4) {
          std::vector<uint8_t> v = e.value;
          v.resize(4, 0);
          append(out, v);
        } else {
          append(out, u32(pos + uint32_t(values.size())));
          append(values, e.value);
          if (values.size() % 2) values.push_back(0);  // word alignment
        }
      }
      uint32_t const next = ifds[i].raw_next >= 0 ? uint32_t(ifds[i].raw_next)
                            : ifds[i].next >= 0   ? at[std::size_t(ifds[i].next)]
                                                  : 0;
      append(out, u32(next));
    }
    append(out, values);
    return out;
  }

  static void append(std::vector<uint8_t>& a, std::vector<uint8_t> const& b) { a.insert(a.end(), b.begin(), b.end()); }

private:
  bool m_big;
};

/// A minimal JPEG header around an EXIF block: SOI, APP0 (JFIF), APP1 "Exif", a DQT-like
/// dummy segment, SOS and EOI (no real image: the EXIF reader stops at SOS).
inline std::vector<uint8_t> jpeg_with_exif(std::vector<uint8_t> const& block, bool with_exif = true) {
  std::vector<uint8_t> j = {0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x10, 'J', 'F', 'I', 'F', 0, 1, 1, 0, 0, 1, 0, 1, 0, 0};
  if (with_exif) {
    std::size_t const len = block.size() + 8;
    std::vector<uint8_t> app1 = {0xFF, 0xE1, uint8_t(len >> 8), uint8_t(len), 'E', 'x', 'i', 'f', 0, 0};
    TiffBlock::append(j, app1);
    TiffBlock::append(j, block);
  }
  TiffBlock::append(j, {0xFF, 0xDB, 0x00, 0x04, 0x00, 0x01, 0xFF, 0xDA, 0x00, 0x02, 0x12, 0x34, 0xFF, 0xD9});
  return j;
}

inline void write_file(std::string const& name, std::vector<uint8_t> const& bytes) {
  std::FILE* fp = std::fopen(name.c_str(), "wb");
  if (!fp) return;
  if (!bytes.empty()) std::fwrite(bytes.data(), 1, bytes.size(), fp);
  std::fclose(fp);
}

} // namespace vw::camera::test

#endif // VW_CAMERA_TESTS_EXIFTESTBLOCKS_H
