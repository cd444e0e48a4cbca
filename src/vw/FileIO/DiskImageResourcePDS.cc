// The PDS driver. Opening parses the label, follows ^IMAGE to the data file and offset, and
// checks that the whole image the IMAGE object describes lies inside that file before
// anything is allocated. Reads pread the needed lines into a packed native buffer, swap
// bytes when the file's order is not the host's, and convert() into the caller's buffer.
// From memory (MemorySource) the same code reads the bytes in place of the descriptor.
#include <vw/FileIO/DiskImageResourcePDS.h>
#include <vw/FileIO/UniqueFd.h>
#include <vw/FileIO/MemorySource.h>
#include <vw/FileIO/detail/AtomicFile.h>
#include <vw/Core/Exception.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace vw {
namespace {

namespace fs = std::filesystem;
__extension__ typedef unsigned __int128 u128;

constexpr bool host_big_endian = std::endian::native == std::endian::big;

std::string upper(std::string s) {
  for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

[[noreturn]] void fail(std::string const& file, std::string const& why) {
  vw_throw(IOErr() << "PDS file \"" << file << "\": " << why);
}

detail::UniqueFd open_readonly(std::string const& file) {
  int const fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) vw_throw(IOErr() << "Unable to open PDS file \"" << file << "\": " << std::strerror(errno));
  return detail::UniqueFd(fd);
}

// The bytes read: a descriptor's file, or a MemorySource when `memory` is set.
struct Bytes {
  int fd = -1;
  MemorySource const* memory = nullptr;
};

int64 file_size(Bytes in, std::string const& file) {
  if (in.memory) return int64(in.memory->size());
  int const fd = in.fd;
  struct stat st;
  if (::fstat(fd, &st) != 0) fail(file, std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail(file, "not a regular file");
  return int64(st.st_size);
}

// Reads exactly len bytes at offset; IOErr on a short read.
void pread_all(Bytes in, std::string const& file, void* out, std::size_t len, uint64 offset) {
  if (in.memory) {  // the same failure as a file's: the end is met at max(offset, size)
    uint64 const size = in.memory->size();
    if (offset > size || len > size - offset)
      fail(file, "unexpected end of file at byte " + std::to_string(std::max(offset, size)));
    if (len) std::memcpy(out, in.memory->data() + offset, len);
    return;
  }
  int const fd = in.fd;
  auto* p = static_cast<unsigned char*>(out);
  while (len > 0) {
    ssize_t const n = ::pread(fd, p, len, off_t(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(file, std::string("read error: ") + std::strerror(errno));
    if (n == 0) fail(file, "unexpected end of file at byte " + std::to_string(offset));
    p += n;
    len -= std::size_t(n);
    offset += uint64(n);
  }
}

std::string read_head(Bytes in, std::string const& file, int64 size, std::size_t limit) {
  std::string head(std::size_t(std::min<int64>(size, int64(limit))), '\0');
  if (!head.empty()) pread_all(in, file, head.data(), head.size(), 0);
  return head;
}

// The label at the start of the file: most labels fit in the first 64 KB; only when the
// parse fails within them are up to max_label_bytes read.
PDSLabel read_label(Bytes in, std::string const& file, int64 size) {
  constexpr std::size_t first = std::size_t(64) << 10;
  std::string head = read_head(in, file, size, first);
  try {
    return PDSLabel(head, file);
  } catch (IOErr const&) {
    if (size <= int64(first)) throw;
  }
  return PDSLabel(read_head(in, file, size, PDSLabel::max_label_bytes), file);
}

// An attached label starts with its version keyword (or the SFDU wrapper some files have).
bool starts_like_label(std::string_view head) {
  std::size_t i = 0;
  while (i < head.size() && (head[i] == ' ' || head[i] == '\t' || head[i] == '\r' || head[i] == '\n')) ++i;
  std::string const start = upper(std::string(head.substr(i, 14)));
  return start.rfind("PDS_VERSION_ID", 0) == 0 || start.rfind("ODL_VERSION_ID", 0) == 0 ||
         start.rfind("CCSD", 0) == 0;
}

// name next to `dir`, or its lower/upper-case spelling when the exact one is absent (labels
// from case-insensitive archives).
std::optional<std::string> sibling(fs::path const& dir, std::string const& name) {
  for (std::string const& n : {name, upper(name), [&] {
         std::string s = name;
         for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
         return s;
       }()}) {
    std::error_code ec;
    fs::path const p = dir / n;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return std::nullopt;
}

struct SampleType {
  bool is_signed = false, is_real = false, big = true;
};

SampleType parse_sample_type(std::string const& file, std::string const& key, std::string const& value) {
  std::string t = upper(value);
  SampleType s;
  bool vax = false;
  for (char const* p : {"MSB_", "SUN_", "MAC_", "LSB_", "PC_", "VAX_", "IEEE_"}) {
    if (t.rfind(p, 0) == 0) {
      std::string const prefix = p;
      s.big = !(prefix == "LSB_" || prefix == "PC_" || prefix == "VAX_");
      vax = prefix == "VAX_";
      t = t.substr(prefix.size());
      break;
    }
  }
  if (t == "UNSIGNED_INTEGER") return s;
  if (t == "INTEGER") { s.is_signed = true; return s; }
  if ((t == "REAL" || t == "FLOAT") && !vax) { s.is_real = s.is_signed = true; return s; }
  fail(file, key + " = " + value.substr(0, 40) + " is not supported (integers and IEEE reals only)");
}

ChannelTypeEnum channel_type_of(SampleType s, int64 bits) {
  if (s.is_real) return bits == 32 ? VW_CHANNEL_FLOAT32 : bits == 64 ? VW_CHANNEL_FLOAT64 : VW_CHANNEL_UNKNOWN;
  switch (bits) {
    case 8: return s.is_signed ? VW_CHANNEL_INT8 : VW_CHANNEL_UINT8;
    case 16: return s.is_signed ? VW_CHANNEL_INT16 : VW_CHANNEL_UINT16;
    case 32: return s.is_signed ? VW_CHANNEL_INT32 : VW_CHANNEL_UINT32;
    case 64: return s.is_signed ? VW_CHANNEL_INT64 : VW_CHANNEL_UINT64;
    default: return VW_CHANNEL_UNKNOWN;
  }
}

void swap_bytes(unsigned char* p, std::size_t count, std::size_t size) {
  switch (size) {
    case 2:
      for (std::size_t i = 0; i < count; ++i, p += 2) {
        uint16 v; std::memcpy(&v, p, 2); v = __builtin_bswap16(v); std::memcpy(p, &v, 2);
      }
      break;
    case 4:
      for (std::size_t i = 0; i < count; ++i, p += 4) {
        uint32 v; std::memcpy(&v, p, 4); v = __builtin_bswap32(v); std::memcpy(p, &v, 4);
      }
      break;
    case 8:
      for (std::size_t i = 0; i < count; ++i, p += 8) {
        uint64 v; std::memcpy(&v, p, 8); v = __builtin_bswap64(v); std::memcpy(p, &v, 8);
      }
      break;
    default: break;
  }
}

// Bytes of pixel data converted at a time.
constexpr std::size_t chunk_bytes = std::size_t(4) << 20;

} // namespace

DiskImageResourcePDS::DiskImageResourcePDS(std::string const& filename) : DiskImageResource(filename) {
  open_label(filename);
  read_image_object();
}

DiskImageResourcePDS::DiskImageResourcePDS(MemorySource const& source)
    : DiskImageResource(source.name()), m_memory(source) {
  open_label(source.name());
  read_image_object();
}

DiskImageResourcePDS::~DiskImageResourcePDS() = default;

// Parses the label (in the file, or beside it) and opens the data file ^IMAGE names.
void DiskImageResourcePDS::open_label(std::string const& filename) {
  MemorySource const* const memory = m_memory ? &*m_memory : nullptr;
  detail::UniqueFd fd = memory ? detail::UniqueFd() : open_readonly(filename);
  int64 const size = file_size({fd.get(), memory}, filename);
  std::string const head = read_head({fd.get(), memory}, filename, size, 64);
  fs::path const path(filename);
  bool const is_lbl = upper(path.extension().string()) == ".LBL";
  bool detached_sibling = false;
  if (is_lbl || starts_like_label(head)) {
    m_label_filename = filename;
    m_fd = std::move(fd);
    m_label = read_label({m_fd.get(), memory}, m_label_filename, size);
  } else if (memory) {  // bytes in memory have no folder, so no .lbl beside them
    fail(filename, "no PDS label (the file does not start with PDS_VERSION_ID and has no .lbl beside it)");
  } else {
    fd.reset();
    std::optional<std::string> lbl;
    for (char const* ext : {".lbl", ".LBL"}) {
      std::error_code ec;
      fs::path p = path;
      p.replace_extension(ext);
      if (fs::is_regular_file(p, ec)) {
        lbl = p.string();
        break;
      }
    }
    if (!lbl)
      fail(filename, "no PDS label (the file does not start with PDS_VERSION_ID and has no .lbl beside it)");
    m_label_filename = *lbl;
    detached_sibling = true;
    detail::UniqueFd const lfd = open_readonly(m_label_filename);
    m_label = read_label({lfd.get()}, m_label_filename, file_size({lfd.get()}, m_label_filename));
  }

  // ^IMAGE: a record number, n <BYTES>, "file", or ("file", record / n <BYTES>).
  std::string const key = m_label.has("^IMAGE") ? "^IMAGE" : "FILE.^IMAGE";
  PDSValue const* pointer = m_label.find(key);
  std::string const scope = key == "^IMAGE" ? "" : "FILE.";
  auto record_bytes = [&]() -> int64 {
    std::string const rk = m_label.has(scope + "RECORD_BYTES") ? scope + "RECORD_BYTES" : "RECORD_BYTES";
    int64 const r = m_label.get<int64>(rk);
    if (r < 1 || r > (int64(1) << 40))
      fail(m_label_filename, rk + " = " + std::to_string(r) + " is not a valid record size");
    return r;
  };
  std::string data_name;
  PDSValue const* position = nullptr;
  if (!pointer) {
    // No pointer: the image follows LABEL_RECORDS records of label.
    if (!m_label.has("LABEL_RECORDS")) fail(m_label_filename, "missing keyword ^IMAGE");
  } else if (pointer->kind == PDSValue::Kind::String || pointer->kind == PDSValue::Kind::Symbol) {
    data_name = pointer->text;
  } else if (pointer->kind == PDSValue::Kind::Sequence && !pointer->items.empty() &&
             pointer->items.size() <= 2 && !pointer->items[0].is_list()) {
    data_name = pointer->items[0].text;
    if (pointer->items.size() == 2) position = &pointer->items[1];
  } else if (pointer->kind == PDSValue::Kind::Word) {
    position = pointer;
  } else {
    fail(m_label_filename, key + " is neither a record, a byte offset nor (\"file\", record)");
  }
  u128 offset = 0;
  if (position) {
    std::optional<int64> const n = position->is_list() ? std::nullopt : parse_pds_integer(position->text);
    if (!n || *n < 1)
      fail(m_label_filename, key + " = " + position->text.substr(0, 40) + " is not a record or byte number (from 1)");
    if (upper(position->unit) == "BYTES")
      offset = u128(*n - 1);
    else
      offset = u128(*n - 1) * u128(uint64(record_bytes()));
  } else if (!pointer) {
    int64 const records = m_label.get<int64>("LABEL_RECORDS");
    if (records < 0) fail(m_label_filename, "LABEL_RECORDS = " + std::to_string(records) + " is negative");
    offset = u128(uint64(records)) * u128(uint64(record_bytes()));
  }

  // The data file: named by the pointer (beside the label), else the .img we were asked to
  // open (for a sibling label), else the label's own file.
  if (!data_name.empty() && memory) {
    // A label in memory reaches no other file; a pointer naming the source itself is fine.
    if (upper(data_name) != upper(path.filename().string()))
      fail(m_label_filename, key + " names the file \"" + data_name + "\", which a label in memory cannot reach");
    m_data_filename = filename;
  } else if (!data_name.empty()) {
    // Pointers name files relative to the label's folder.
    if (fs::path(data_name).is_absolute())
      fail(m_label_filename, key + " names the absolute path \"" + data_name + "\"");
    auto found = sibling(fs::path(m_label_filename).parent_path(), data_name);
    if (!found) fail(m_label_filename, key + " names \"" + data_name + "\", which does not exist");
    m_data_filename = *found;
  } else {
    m_data_filename = detached_sibling ? filename : m_label_filename;
  }
  if (m_fd && m_data_filename != m_label_filename) m_fd.reset();
  if (!m_fd && !memory) m_fd = open_readonly(m_data_filename);
  int64 const data_size = file_size({m_fd.get(), memory}, m_data_filename);

  bool const attached = m_data_filename == m_label_filename;
  if (attached && m_label.has("LABEL_RECORDS") && m_label.has("RECORD_BYTES")) {
    int64 const records = m_label.get<int64>("LABEL_RECORDS");
    u128 const label_bytes = u128(uint64(std::max<int64>(records, 0))) * u128(uint64(record_bytes()));
    if (records < 1 || label_bytes > u128(uint64(data_size)) || label_bytes + 2 < m_label.end_offset())
      fail(m_label_filename, "LABEL_RECORDS = " + std::to_string(records) +
                                 " does not match the label (" + std::to_string(m_label.end_offset()) +
                                 " bytes) and the file (" + std::to_string(data_size) + " bytes)");
  }
  if (attached && offset < u128(m_label.end_offset()))
    fail(m_label_filename, key + " points into the label (byte " + std::to_string(uint64(offset)) +
                               ", the label ends at byte " + std::to_string(m_label.end_offset()) + ")");
  if (offset >= u128(uint64(data_size)))
    fail(m_data_filename, key + " points past the end of the file (" + std::to_string(data_size) + " bytes)");
  m_offset = uint64(offset);
}

// The IMAGE object: dimensions, sample type and layout, checked against the data file.
void DiskImageResourcePDS::read_image_object() {
  std::string const obj = m_label.find_object("IMAGE") ? "IMAGE." : "FILE.IMAGE.";
  if (!m_label.find_object(obj.substr(0, obj.size() - 1)))
    fail(m_label_filename, "no IMAGE object in the label");
  auto get = [&](char const* name, int64 lo, int64 hi, std::optional<int64> dflt) {
    std::string const key = obj + name;
    int64 const v = dflt ? m_label.get_optional<int64>(key).value_or(*dflt) : m_label.get<int64>(key);
    if (v < lo || v > hi)
      fail(m_label_filename, key + " = " + std::to_string(v) + " is out of range " +
                                 std::to_string(lo) + ".." + std::to_string(hi));
    return v;
  };
  int64 const max32 = std::numeric_limits<int32>::max();
  int64 const lines = get("LINES", 1, max32, std::nullopt);
  int64 const samples = get("LINE_SAMPLES", 1, max32, std::nullopt);
  m_bands = int32(get("BANDS", 1, max_bands, 1));
  m_prefix = get("LINE_PREFIX_BYTES", 0, max32, 0);
  m_suffix = get("LINE_SUFFIX_BYTES", 0, max32, 0);
  int64 const bits = get("SAMPLE_BITS", 1, 64, std::nullopt);
  SampleType const st =
      parse_sample_type(m_label_filename, obj + "SAMPLE_TYPE", m_label.get<std::string>(obj + "SAMPLE_TYPE"));
  ChannelTypeEnum const ct = channel_type_of(st, bits);
  if (ct == VW_CHANNEL_UNKNOWN)
    fail(m_label_filename, obj + "SAMPLE_BITS = " + std::to_string(bits) + " is not supported for " +
                               m_label.get<std::string>(obj + "SAMPLE_TYPE"));
  m_big_endian = st.big;
  std::string const storage = upper(m_label.get_optional<std::string>(obj + "BAND_STORAGE_TYPE").value_or("BAND_SEQUENTIAL"));
  if (storage == "BAND_SEQUENTIAL") m_storage = BandStorage::BandSequential;
  else if (storage == "LINE_INTERLEAVED") m_storage = BandStorage::LineInterleaved;
  else if (storage == "SAMPLE_INTERLEAVED") m_storage = BandStorage::SampleInterleaved;
  else fail(m_label_filename, obj + "BAND_STORAGE_TYPE = " + storage.substr(0, 40) + " is not supported");

  // The whole image must lie in the file: checked before anything is allocated.
  u128 const bps = bits / 8;
  u128 const pixels = u128(uint64(samples)) * bps;
  // A line record: prefix, one line of one band (BSQ) or of all bands (BIL, BIP), suffix.
  u128 const records = m_storage == BandStorage::BandSequential ? u128(uint64(lines)) * u128(uint64(m_bands))
                                                                : u128(uint64(lines));
  u128 const record = u128(uint64(m_prefix + m_suffix)) +
                      pixels * (m_storage == BandStorage::BandSequential ? 1 : u128(uint64(m_bands)));
  u128 const total = records * record;
  int64 const data_size = file_size(Bytes{m_fd.get(), m_memory ? &*m_memory : nullptr}, m_data_filename);
  if (u128(m_offset) + total > u128(uint64(data_size)))
    fail(m_data_filename, "the IMAGE object (LINES = " + std::to_string(lines) + ", LINE_SAMPLES = " +
                              std::to_string(samples) + ", BANDS = " + std::to_string(m_bands) +
                              ", SAMPLE_BITS = " + std::to_string(bits) + ") needs more than the " +
                              std::to_string(uint64(data_size) - m_offset) + " bytes after byte " +
                              std::to_string(m_offset) + " of the file");

  auto real_constant = [&](char const* name) -> std::optional<double> {
    std::string const key = obj + name;
    PDSValue const* v = m_label.find(key);
    if (!v) return std::nullopt;
    if (!v->is_list() && v->text.find('#') != std::string::npos && st.is_real) {
      // A radix constant of a real image is the bit pattern of the real.
      auto bitsv = parse_pds_integer(v->text);
      if (!bitsv) fail(m_label_filename, key + " = " + v->text.substr(0, 40) + " is not a number");
      if (bits == 32) return double(std::bit_cast<float>(uint32(uint64(*bitsv))));
      return std::bit_cast<double>(uint64(*bitsv));
    }
    return m_label.get<double>(key);
  };
  m_value_offset = real_constant("OFFSET");
  m_scaling_factor = real_constant("SCALING_FACTOR");
  m_missing_constant = real_constant("MISSING_CONSTANT");

  m_format.cols = int32(samples);
  m_format.rows = int32(lines);
  m_format.planes = m_bands;
  m_format.pixel_format = m_bands == 1 ? VW_PIXEL_GRAY : VW_PIXEL_SCALAR;
  m_format.channel_type = ct;
}

Vector2i DiskImageResourcePDS::native_block_size() const {
  return Vector2i(cols(), std::max(1, std::min(rows(), 256)));
}

// The samples of bbox, in the file's byte order, packed: [band][row][col] for band
// sequential and line interleaved files, [row][col][band] for sample interleaved ones.
void DiskImageResourcePDS::read_rows(unsigned char* out, BBox2i const& bbox) const {
  std::size_t const bps = channel_size(channel_type());
  std::size_t const w = std::size_t(bbox.width()), h = std::size_t(bbox.height());
  uint64 const band_line = uint64(cols()) * bps;
  uint64 const line = uint64(m_prefix) + uint64(m_suffix) +
                      band_line * (m_storage == BandStorage::BandSequential ? 1 : uint64(m_bands));
  // Reads `count` rows of `len` bytes, `stride` apart from `first`, to out rows of len bytes:
  // as one span when the gaps are small, row by row otherwise.
  Bytes const in{m_fd.get(), m_memory ? &*m_memory : nullptr};
  auto fetch = [&](uint64 first, uint64 stride, std::size_t count, std::size_t len, unsigned char* dst) {
    uint64 const span = stride * (count - 1) + len;
    if (stride == len) {
      pread_all(in, m_data_filename, dst, std::size_t(span), first);
    } else if (span <= 2 * uint64(len) * count + 65536) {
      std::vector<unsigned char> tmp(static_cast<std::size_t>(span));
      pread_all(in, m_data_filename, tmp.data(), tmp.size(), first);
      for (std::size_t r = 0; r < count; ++r) std::memcpy(dst + r * len, tmp.data() + r * stride, len);
    } else {
      for (std::size_t r = 0; r < count; ++r) pread_all(in, m_data_filename, dst + r * len, len, first + r * stride);
    }
  };
  uint64 const x0 = uint64(bbox.min()(0)), y0 = uint64(bbox.min()(1));
  switch (m_storage) {
    case BandStorage::BandSequential:
      for (int32 b = 0; b < m_bands; ++b)
        fetch(m_offset + (uint64(b) * uint64(rows()) + y0) * line + uint64(m_prefix) + x0 * bps, line, h, w * bps,
              out + std::size_t(b) * h * w * bps);
      break;
    case BandStorage::LineInterleaved:
      for (int32 b = 0; b < m_bands; ++b)
        fetch(m_offset + y0 * line + uint64(m_prefix) + uint64(b) * band_line + x0 * bps, line, h, w * bps,
              out + std::size_t(b) * h * w * bps);
      break;
    case BandStorage::SampleInterleaved:
      fetch(m_offset + y0 * line + uint64(m_prefix) + x0 * bps * uint64(m_bands), line, h,
            w * bps * std::size_t(m_bands), out);
      break;
  }
  if (m_big_endian != host_big_endian) swap_bytes(out, w * h * std::size_t(m_bands), bps);
}

void DiskImageResourcePDS::read(ImageBuffer const& dst, BBox2i const& bbox) const {
  if (!m_fd && !m_memory) vw_throw(ArgumentErr() << "PDS file \"" << m_filename << "\": not open for reading");
  if (bbox.min()(0) < 0 || bbox.min()(1) < 0 || bbox.max()(0) > cols() || bbox.max()(1) > rows() ||
      bbox.width() < 0 || bbox.height() < 0)
    vw_throw(ArgumentErr() << "PDS file \"" << m_filename << "\": read region outside the "
                           << cols() << "x" << rows() << " image");
  if (dst.cols() != bbox.width() || dst.rows() != bbox.height() || dst.planes() != planes())
    vw_throw(ArgumentErr() << "PDS file \"" << m_filename << "\": destination is " << dst.cols() << "x"
                           << dst.rows() << "x" << dst.planes() << " for a " << bbox.width() << "x"
                           << bbox.height() << "x" << planes() << " region");
  if (bbox.width() == 0 || bbox.height() == 0) return;
  std::size_t const bps = channel_size(channel_type());
  std::size_t const row_bytes = std::size_t(bbox.width()) * bps * std::size_t(m_bands);
  int32 const chunk_rows = int32(std::clamp<std::size_t>(chunk_bytes / row_bytes, 1, std::size_t(bbox.height())));
  std::vector<uint64> packed((row_bytes * std::size_t(chunk_rows) + 7) / 8);
  auto* bytes = reinterpret_cast<unsigned char*>(packed.data());
  for (int32 y = bbox.min()(1); y < bbox.max()(1); y += chunk_rows) {
    int32 const h = std::min(chunk_rows, bbox.max()(1) - y);
    BBox2i const part(bbox.min()(0), y, bbox.width(), h);
    read_rows(bytes, part);
    ImageFormat f = m_format;
    f.cols = bbox.width();
    f.rows = h;
    std::ptrdiff_t const s = std::ptrdiff_t(bps), wd = bbox.width(), nb = m_bands;
    ImageBuffer src = m_storage == BandStorage::SampleInterleaved
                          ? ImageBuffer(bytes, f, s * nb, s * nb * wd, s)
                          : ImageBuffer(bytes, f, s, s * wd, s * wd * h);
    ImageFormat df = dst.format;
    df.rows = h;
    ImageBuffer out(static_cast<unsigned char*>(dst.data) + std::ptrdiff_t(y - bbox.min()(1)) * dst.rstride, df,
                    dst.cstride, dst.rstride, dst.pstride);
    convert(out, src, read_conversion(dst));
  }
}

// ---------------------------------------------------------------------------------------
// Writing

DiskImageResourcePDS::DiskImageResourcePDS(std::string const& filename, ImageFormat const& format,
                                           ImageWriteOptions const&)
    : DiskImageResource(filename) {
  int32 const channels = num_channels(format.pixel_format);
  if (format.cols <= 0 || format.rows <= 0 || format.planes <= 0)
    vw_throw(ArgumentErr() << "PDS file \"" << filename << "\": cannot create a " << format.cols << "x"
                           << format.rows << "x" << format.planes << " image");
  if (channels == 0 || format.channel_type == VW_CHANNEL_UNKNOWN)
    vw_throw(ArgumentErr() << "PDS file \"" << filename << "\": unsupported pixel format "
                           << pixel_format_name(format.pixel_format) << " of "
                           << channel_type_name(format.channel_type));
  if (int64(channels) * format.planes > max_bands)
    vw_throw(ArgumentErr() << "PDS file \"" << filename << "\": " << format.planes << " planes of "
                           << channels << " channels exceed " << max_bands << " bands");
  m_format = format;
  if (is_generic_pixel_format(format.pixel_format) && format.planes == 1) {
    m_format.pixel_format = VW_PIXEL_SCALAR;  // bands, read back as planes
    m_format.planes = channels;
  }
  m_bands = channels * format.planes;
  m_storage = BandStorage::BandSequential;
  m_data_filename = m_label_filename = filename;
  m_rows_written.assign(std::size_t(format.rows), false);
  m_rows_left = format.rows;
  m_out = std::make_unique<AtomicFileWriter>(filename, "PDS");
}

void DiskImageResourcePDS::set_big_endian(bool big) {
  if (!m_out || m_header_written)
    vw_throw(ArgumentErr() << "PDS file \"" << m_filename << "\": the byte order is set before writing");
  m_big_endian = big;
}

// The attached label, padded to whole records of one line of one band each.
void DiskImageResourcePDS::write_header() {
  ChannelTypeEnum const ct = channel_type();
  std::size_t const bps = channel_size(ct);
  bool const real = channel_type_is_float(ct);
  bool const is_signed = ct == VW_CHANNEL_INT8 || ct == VW_CHANNEL_INT16 || ct == VW_CHANNEL_INT32 ||
                         ct == VW_CHANNEL_INT64;
  std::string const sample_type = real ? (m_big_endian ? "IEEE_REAL" : "PC_REAL")
                                       : std::string(m_big_endian ? "MSB_" : "LSB_") +
                                             (is_signed ? "INTEGER" : "UNSIGNED_INTEGER");
  uint64 const record_bytes = uint64(cols()) * bps;
  uint64 const data_records = uint64(rows()) * uint64(m_bands);
  uint64 label_records = 1;
  std::string text;
  for (;;) {
    std::ostringstream os;
    os << "PDS_VERSION_ID = PDS3\r\n"
       << "RECORD_TYPE = FIXED_LENGTH\r\n"
       << "RECORD_BYTES = " << record_bytes << "\r\n"
       << "FILE_RECORDS = " << label_records + data_records << "\r\n"
       << "LABEL_RECORDS = " << label_records << "\r\n"
       << "^IMAGE = " << label_records + 1 << "\r\n"
       << "OBJECT = IMAGE\r\n"
       << "  LINES = " << rows() << "\r\n"
       << "  LINE_SAMPLES = " << cols() << "\r\n"
       << "  BANDS = " << m_bands << "\r\n"
       << "  SAMPLE_TYPE = " << sample_type << "\r\n"
       << "  SAMPLE_BITS = " << bps * 8 << "\r\n"
       << "  BAND_STORAGE_TYPE = BAND_SEQUENTIAL\r\n"
       << "END_OBJECT = IMAGE\r\n"
       << "END\r\n";
    text = os.str();
    uint64 const needed = (text.size() + record_bytes - 1) / record_bytes;
    if (needed <= label_records) break;
    label_records = needed;
  }
  m_offset = label_records * record_bytes;
  text.resize(std::size_t(m_offset), ' ');
  int const fd = ::fileno(m_out->file());
  if (::pwrite(fd, text.data(), text.size(), 0) != ssize_t(text.size()))
    m_out->fail(std::string("cannot write the label: ") + std::strerror(errno));
  m_header_written = true;
}

void DiskImageResourcePDS::write(ImageBuffer const& src, BBox2i const& bbox) {
  if (!m_out) vw_throw(ArgumentErr() << "PDS file \"" << m_filename << "\": not open for writing");
  if (bbox.min()(0) != 0 || bbox.width() != cols() || bbox.min()(1) < 0 || bbox.height() <= 0 ||
      bbox.max()(1) > rows())
    vw_throw(ArgumentErr() << "PDS file \"" << m_filename << "\": writes must be whole rows of the "
                           << cols() << "x" << rows() << " image");
  for (int32 y = bbox.min()(1); y < bbox.max()(1); ++y)
    if (m_rows_written[std::size_t(y)])
      vw_throw(ArgumentErr() << "PDS file \"" << m_filename << "\": row " << y << " written twice");
  if (!m_header_written) write_header();

  int32 const h = bbox.height();
  std::size_t const bps = channel_size(channel_type());
  std::size_t const nch = std::size_t(num_channels(pixel_format()));
  std::size_t const w = std::size_t(cols());
  ImageFormat f = m_format;
  f.rows = h;
  std::vector<uint64> native((w * std::size_t(h) * nch * std::size_t(planes()) * bps + 7) / 8);
  auto* bytes = reinterpret_cast<unsigned char*>(native.data());
  convert(ImageBuffer::contiguous(bytes, f), src, write_conversion(src));

  // Band p * channels + c gets channel c of plane p; its rows of this block are contiguous.
  std::vector<unsigned char> band(w * std::size_t(h) * bps);
  int const fd = ::fileno(m_out->file());
  for (int32 p = 0; p < planes(); ++p)
    for (std::size_t c = 0; c < nch; ++c) {
      unsigned char const* plane = bytes + std::size_t(p) * std::size_t(h) * w * nch * bps;
      for (std::size_t i = 0; i < w * std::size_t(h); ++i)
        std::memcpy(band.data() + i * bps, plane + (i * nch + c) * bps, bps);
      if (m_big_endian != host_big_endian) swap_bytes(band.data(), w * std::size_t(h), bps);
      uint64 const b = uint64(p) * nch + c;
      uint64 const at = m_offset + (b * uint64(rows()) + uint64(bbox.min()(1))) * w * bps;
      if (::pwrite(fd, band.data(), band.size(), off_t(at)) != ssize_t(band.size()))
        m_out->fail(std::string("write error: ") + std::strerror(errno));
    }
  for (int32 y = bbox.min()(1); y < bbox.max()(1); ++y) m_rows_written[std::size_t(y)] = true;
  m_rows_left -= h;
  if (m_rows_left == 0) {
    m_out->commit();
    m_out.reset();
  }
}

bool DiskImageResourcePDS::has_label(std::string const& filename) {
  fs::path const path(filename);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  if (upper(path.extension().string()) == ".LBL") return true;
  for (char const* ext : {".lbl", ".LBL"}) {
    fs::path p = path;
    if (fs::is_regular_file(p.replace_extension(ext), ec)) return true;
  }
  try {
    detail::UniqueFd const fd = open_readonly(filename);
    return starts_like_label(read_head({fd.get()}, filename, file_size({fd.get()}, filename), 64));
  } catch (Exception const&) {
    return false;
  }
}

std::unique_ptr<DiskImageResource> DiskImageResourcePDS::construct_open(std::string const& filename) {
  return std::make_unique<DiskImageResourcePDS>(filename);
}

std::unique_ptr<DiskImageResource> DiskImageResourcePDS::construct_open_memory(MemorySource const& source) {
  return std::make_unique<DiskImageResourcePDS>(source);
}

std::unique_ptr<DiskImageResource> DiskImageResourcePDS::construct_create(std::string const& filename,
                                                                          ImageFormat const& format,
                                                                          ImageWriteOptions const& options) {
  return std::make_unique<DiskImageResourcePDS>(filename, format, options);
}

} // namespace vw
