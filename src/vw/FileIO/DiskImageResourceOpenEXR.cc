// The OpenEXR driver. Before the Imf library sees a file, check_exr_file() walks its headers
// itself, with every length checked against the file size, and refuses what would make
// OpenEXR allocate more than the file could justify (a data window of 10^9 x 10^9 pixels, a
// tile of 2^31 x 2^31, more chunk offsets than the file has bytes). Imf reports errors as
// exceptions (Iex::BaseExc, a std::exception); every call into it is wrapped, and its
// messages become IOErr naming the file. Bytes in memory take the same walk and reach Imf
// through MemoryIStream.
#include <vw/FileIO/DiskImageResourceOpenEXR.h>
#include <vw/FileIO/MemorySource.h>
#include <vw/FileIO/detail/ScopeFail.h>
#include <vw/FileIO/detail/ClaimedSize.h>
#include <vw/FileIO/detail/AtomicFile.h>
#include <vw/Core/Exception.h>

#include <Iex.h>
#include <Imath/half.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfThreading.h>
#include <ImfTiledInputFile.h>
#include <ImfTiledOutputFile.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <optional>
#include <utility>
#include <sys/stat.h>

namespace vw {
namespace {

// ---------------------------------------------------------------------------------------
// The header walk (OpenEXR file layout: magic, version and flags, then one header of
// attributes "name\0type\0<int32 size><value>" ended by an empty name, or for multi-part
// files several such headers ended by an empty header).

constexpr uint32 exr_magic = 20000630;
constexpr uint32 flag_tiled = 0x200, flag_long_names = 0x400, flag_deep = 0x800,
                 flag_multipart = 0x1000;

struct ExrChannel {
  std::string name;
  int type = -1;  // 0 UINT, 1 HALF, 2 FLOAT
  int x_sampling = 1, y_sampling = 1;
};

struct ExrPart {
  bool has_window = false, has_compression = false, has_tiles = false;
  int64 xmin = 0, ymin = 0, xmax = -1, ymax = -1;
  int compression = -1;
  uint32 tile_x = 0, tile_y = 0;
  int level_mode = 0, rounding_mode = 0;
  std::string type;  // "scanlineimage", "tiledimage", "deepscanline", "deeptile" or ""
  int64 chunk_count_attr = -1;
  std::vector<ExrChannel> channels;
  int attributes = 0;
};

struct ExrFileInfo {
  uint32 flags = 0;
  std::vector<ExrPart> parts;
  bool tiled = false;  // part 0
};

[[noreturn]] void bad_file(std::string const& filename, std::string const& reason) {
  vw_throw(IOErr() << "OpenEXR file \"" << filename << "\": " << reason);
}

// Reads a FILE* with every length checked against what is left of the file.
class HeaderReader {
public:
  HeaderReader(std::FILE* fp, uint64 size, std::string const& filename)
      : m_fp(fp), m_left(size), m_filename(filename) {}
  uint64 left() const { return m_left; }
  void bytes(void* out, uint64 n) {
    if (n > m_left || std::fread(out, 1, std::size_t(n), m_fp) != n)
      bad_file(m_filename, "truncated header");
    m_left -= n;
  }
  void skip(uint64 n) {
    if (n > m_left || ::fseeko(m_fp, off_t(n), SEEK_CUR) != 0) bad_file(m_filename, "truncated header");
    m_left -= n;
  }
  int32 i32() {
    unsigned char b[4];
    bytes(b, 4);
    return int32(uint32(b[0]) | uint32(b[1]) << 8 | uint32(b[2]) << 16 | uint32(b[3]) << 24);
  }
  // A NUL-terminated name of at most max_len characters.
  std::string name(std::size_t max_len) {
    std::string s;
    for (;;) {
      char c;
      bytes(&c, 1);
      if (c == '\0') return s;
      if (s.size() == max_len) bad_file(m_filename, "attribute name too long");
      s.push_back(c);
    }
  }

private:
  std::FILE* m_fp;
  uint64 m_left;
  std::string const& m_filename;
};

int32 le32(unsigned char const* p) {
  return int32(uint32(p[0]) | uint32(p[1]) << 8 | uint32(p[2]) << 16 | uint32(p[3]) << 24);
}

std::vector<ExrChannel> parse_channel_list(std::vector<unsigned char> const& v,
                                           std::string const& filename) {
  std::vector<ExrChannel> list;
  std::size_t i = 0;
  for (;;) {
    std::size_t const end = std::find(v.begin() + std::ptrdiff_t(i), v.end(), '\0') - v.begin();
    if (end == v.size()) bad_file(filename, "malformed channel list");
    if (end == i) {  // the empty name that ends the list, which must end the attribute
      if (end + 1 != v.size()) bad_file(filename, "malformed channel list");
      break;
    }
    ExrChannel c;
    c.name.assign(reinterpret_cast<char const*>(v.data()) + i, end - i);
    i = end + 1;
    if (v.size() - i < 16) bad_file(filename, "malformed channel list");
    c.type = le32(&v[i]);
    c.x_sampling = le32(&v[i + 8]);
    c.y_sampling = le32(&v[i + 12]);
    i += 16;
    if (c.type < 0 || c.type > 2)
      bad_file(filename, "channel \"" + c.name + "\" has unknown pixel type " + std::to_string(c.type));
    list.push_back(std::move(c));
    if (int(list.size()) > DiskImageResourceOpenEXR::max_channels)
      bad_file(filename, "more than " + std::to_string(DiskImageResourceOpenEXR::max_channels) +
                             " channels");
  }
  return list;
}

// The size OpenEXR's reader of a built-in attribute type consumes whatever size the file
// declares (it reads its fields, not `size` bytes), or -1 for the types that honour the
// declared size. A file declaring another size would put the library out of step with this
// walk, and it would then read garbage as an attribute size and allocate it (2 GB at a time).
int fixed_attribute_size(std::string const& type) {
  static constexpr std::pair<char const*, int> sizes[] = {
      {"box2i", 16}, {"box2f", 16}, {"chromaticities", 32}, {"compression", 1},
      {"deepImageState", 1}, {"double", 8}, {"envmap", 1}, {"float", 4}, {"int", 4},
      {"keycode", 28}, {"lineOrder", 1}, {"m33d", 72}, {"m33f", 36}, {"m44d", 128},
      {"m44f", 64}, {"rational", 8}, {"tiledesc", 9}, {"timecode", 8}, {"v2d", 16},
      {"v2f", 8}, {"v2i", 8}, {"v3d", 24}, {"v3f", 12}, {"v3i", 12}};
  for (auto const& [name, size] : sizes)
    if (type == name) return size;
  return -1;
}

// Checks that the library's reading of a variable-sized built-in attribute ends where the
// declared size does. `v` holds the attribute's bytes.
void check_variable_attribute(std::string const& name, std::string const& type,
                              std::vector<unsigned char> const& v, std::string const& filename) {
  auto bad = [&] { bad_file(filename, "malformed " + type + " attribute \"" + name + "\""); };
  if (type == "preview") {  // width, height, then 4 bytes per pixel
    if (v.size() < 8) bad();
    uint64 const w = uint32(le32(v.data())), h = uint32(le32(v.data() + 4));
    if (w * h * 4 != v.size() - 8) bad();
  } else if (type == "stringvector") {  // strings each after its int32 length
    std::size_t i = 0;
    while (i < v.size()) {
      if (v.size() - i < 4) bad();
      int32 const n = le32(v.data() + i);
      i += 4;
      if (n < 0 || std::size_t(n) > v.size() - i) bad();
      i += std::size_t(n);
    }
  } else if (type == "floatvector") {
    if (v.size() % 4 != 0) bad();
  } else if (type == "idmanifest") {  // an int32 (uncompressed size), then the data
    if (v.size() < 4 || le32(v.data()) < 0) bad();
  }
}

// One header; an empty one (no attributes) ends the headers of a multi-part file.
ExrPart parse_header(HeaderReader& in, std::size_t max_name, std::string const& filename) {
  ExrPart part;
  for (;;) {
    std::string const name = in.name(max_name);
    if (name.empty()) return part;
    ++part.attributes;
    std::string const type = in.name(max_name);
    int32 const size = in.i32();
    if (size < 0 || uint64(size) > in.left())
      bad_file(filename, "attribute \"" + name + "\" is longer than the file");
    if (int const fixed = fixed_attribute_size(type); fixed >= 0 && size != fixed)
      bad_file(filename, "attribute \"" + name + "\" of type " + type + " has " +
                             std::to_string(size) + " bytes, not " + std::to_string(fixed));
    if (name == "channels" && type == "chlist") {
      if (size > (1 << 20)) bad_file(filename, "channel list too long");
      std::vector<unsigned char> v(std::size_t(size) + 0);
      in.bytes(v.data(), uint64(size));
      part.channels = parse_channel_list(v, filename);
    } else if (name == "dataWindow" && type == "box2i" && size == 16) {
      part.xmin = in.i32();
      part.ymin = in.i32();
      part.xmax = in.i32();
      part.ymax = in.i32();
      part.has_window = true;
    } else if (name == "compression" && type == "compression" && size == 1) {
      unsigned char c;
      in.bytes(&c, 1);
      part.compression = c;
      part.has_compression = true;
    } else if (name == "tiles" && type == "tiledesc" && size == 9) {
      part.tile_x = uint32(in.i32());
      part.tile_y = uint32(in.i32());
      unsigned char mode;
      in.bytes(&mode, 1);
      part.level_mode = mode & 0x0f;
      part.rounding_mode = mode >> 4;
      part.has_tiles = true;
    } else if (name == "type" && type == "string" && size <= 64) {
      part.type.resize(std::size_t(size));
      in.bytes(part.type.data(), uint64(size));
    } else if (name == "chunkCount" && type == "int" && size == 4) {
      part.chunk_count_attr = in.i32();
    } else if (type == "preview" || type == "stringvector" || type == "floatvector" ||
               type == "idmanifest") {
      if (size > (1 << 24)) bad_file(filename, "attribute \"" + name + "\" too long");
      std::vector<unsigned char> v(static_cast<std::size_t>(size));
      in.bytes(v.data(), uint64(size));
      check_variable_attribute(name, type, v, filename);
    } else {
      in.skip(uint64(size));
    }
  }
}

int lines_per_chunk(int compression) {
  switch (compression) {
    case 0: case 1: case 2: return 1;     // none, RLE, ZIPS
    case 3: case 5: return 16;            // ZIP, PXR24
    case 4: case 6: case 7: case 8: return 32;  // PIZ, B44, B44A, DWAA
    case 9: return 256;                   // DWAB
    default: return 0;
  }
}

uint64 ceil_div(uint64 a, uint64 b) { return (a + b - 1) / b; }

// Levels of a mipmap/ripmap along a side of `size` pixels, and a level's size.
int num_levels(uint64 size, int rounding) {
  int n = 0;
  while ((uint64(1) << n) < size && n < 40) ++n;  // n = ceil(log2(size))
  if (rounding == 0 && (uint64(1) << n) != size) --n;  // floor
  return n + 1;
}
uint64 level_size(uint64 size, int level, int rounding) {
  uint64 const s = rounding == 0 ? size >> level : (size + (uint64(1) << level) - 1) >> level;
  return std::max<uint64>(s, 1);
}

// The chunks (scanline blocks or tiles of all levels) of a checked part.
uint64 chunk_count(ExrPart const& p, bool tiled) {
  uint64 const w = uint64(p.xmax - p.xmin + 1), h = uint64(p.ymax - p.ymin + 1);
  if (!tiled) return ceil_div(h, uint64(lines_per_chunk(p.compression)));
  auto tiles = [&](uint64 lw, uint64 lh) { return ceil_div(lw, p.tile_x) * ceil_div(lh, p.tile_y); };
  uint64 n = 0;
  if (p.level_mode == 0) {
    n = tiles(w, h);
  } else if (p.level_mode == 1) {
    int const levels = num_levels(std::max(w, h), p.rounding_mode);
    for (int l = 0; l < levels; ++l)
      n += tiles(level_size(w, l, p.rounding_mode), level_size(h, l, p.rounding_mode));
  } else {
    int const lx = num_levels(w, p.rounding_mode), ly = num_levels(h, p.rounding_mode);
    for (int i = 0; i < lx; ++i)
      for (int j = 0; j < ly; ++j)
        n += tiles(level_size(w, i, p.rounding_mode), level_size(h, j, p.rounding_mode));
  }
  return n;
}

bool part_is_tiled(ExrPart const& p, uint32 flags) {
  if (!p.type.empty()) return p.type == "tiledimage" || p.type == "deeptile";
  return (flags & flag_tiled) != 0;
}
bool part_is_deep(ExrPart const& p, uint32 flags) {
  if (!p.type.empty()) return p.type == "deepscanline" || p.type == "deeptile";
  return (flags & flag_deep) != 0;
}

// Checks a part's window, channels and chunk sizes against the driver's limits.
void check_part(ExrPart const& p, bool tiled, bool deep, std::string const& filename) {
  if (!p.has_window || !p.has_compression || p.channels.empty())
    bad_file(filename, p.channels.empty() ? "no channels" : "header lacks dataWindow or compression");
  if (p.xmax < p.xmin || p.ymax < p.ymin)
    bad_file(filename, "empty or inverted data window");
  uint64 const w = uint64(p.xmax - p.xmin + 1), h = uint64(p.ymax - p.ymin + 1);
  std::string const problem = detail::claimed_size_problem(w, h, DiskImageResourceOpenEXR::max_pixels);
  if (!problem.empty()) bad_file(filename, "data window: " + problem);
  if (lines_per_chunk(p.compression) == 0)
    bad_file(filename, "unknown compression " + std::to_string(p.compression));
  if (tiled) {
    if (!p.has_tiles) bad_file(filename, "tiled part without a tile description");
    if (p.tile_x == 0 || p.tile_y == 0 || p.tile_x > 0x7fffffffu || p.tile_y > 0x7fffffffu ||
        p.level_mode > 2 || p.rounding_mode > 1)
      bad_file(filename, "invalid tile description");
  }
  if (deep) return;  // sample counts vary; only the offset table is checked
  uint64 pixel_bytes = 0;
  for (auto const& c : p.channels) pixel_bytes += c.type == 1 ? 2 : 4;
  uint64 const chunk_pixels = tiled ? uint64(p.tile_x) * p.tile_y
                                    : w * uint64(lines_per_chunk(p.compression));
  // Written as a division: tile_x * tile_y * pixel_bytes may overflow 64 bits.
  if (chunk_pixels > DiskImageResourceOpenEXR::max_chunk_bytes / pixel_bytes)
    bad_file(filename, std::string(tiled ? "tiles" : "scanline chunks") + " of " +
                           std::to_string(chunk_pixels) + " pixels are over the limit of " +
                           std::to_string(DiskImageResourceOpenEXR::max_chunk_bytes) + " bytes");
}

// The headers of the file, or of the bytes in memory, named `filename` in messages.
ExrFileInfo check_exr_file(std::string const& filename, MemorySource const* memory) {
  FilePtr const file = InputSource{filename, memory}.open("OpenEXR");
  std::FILE* const fp = file.get();
  uint64 size = memory ? uint64(memory->size()) : 0;
  if (!memory) {
    struct stat st;
    if (::fstat(::fileno(fp), &st) != 0 || !S_ISREG(st.st_mode)) bad_file(filename, "not a regular file");
    size = uint64(st.st_size);
  }
  HeaderReader in(fp, size, filename);
  unsigned char magic[8];
  if (in.left() < 8) bad_file(filename, "not an OpenEXR file (too short)");
  in.bytes(magic, 8);
  if (uint32(le32(magic)) != exr_magic) bad_file(filename, "not an OpenEXR file (bad magic number)");
  ExrFileInfo info;
  info.flags = uint32(le32(magic + 4));
  if ((info.flags & 0xff) != 2) bad_file(filename, "unsupported OpenEXR version " + std::to_string(info.flags & 0xff));
  if (info.flags & ~uint32(0xff | flag_tiled | flag_long_names | flag_deep | flag_multipart))
    bad_file(filename, "unknown format flags");
  std::size_t const max_name = (info.flags & flag_long_names) ? 255 : 31;
  bool const multipart = info.flags & flag_multipart;
  for (;;) {
    ExrPart part = parse_header(in, max_name, filename);
    if (part.attributes == 0) {
      if (!multipart || info.parts.empty()) bad_file(filename, "empty header");
      break;
    }
    info.parts.push_back(std::move(part));
    if (!multipart) break;
  }
  uint64 offsets = 0;  // entries of the chunk offset tables that follow the headers
  for (std::size_t i = 0; i < info.parts.size(); ++i) {
    ExrPart const& p = info.parts[i];
    bool const tiled = part_is_tiled(p, info.flags), deep = part_is_deep(p, info.flags);
    check_part(p, tiled, deep, filename);
    uint64 const n = std::max<uint64>(chunk_count(p, tiled), p.chunk_count_attr > 0 ? uint64(p.chunk_count_attr) : 0);
    offsets += n;
    if (offsets > in.left() / 8)
      bad_file(filename, "the file is too short for its " + std::to_string(offsets) + " chunks");
  }
  ExrPart const& p0 = info.parts.front();
  if (part_is_deep(p0, info.flags)) bad_file(filename, "deep data is not supported");
  if (!p0.type.empty() && p0.type != "scanlineimage" && p0.type != "tiledimage")
    bad_file(filename, "unknown part type \"" + p0.type + "\"");
  for (auto const& c : p0.channels)
    if (c.x_sampling != 1 || c.y_sampling != 1)
      bad_file(filename, "channel \"" + c.name + "\" is subsampled, which is not supported");
  info.tiled = part_is_tiled(p0, info.flags);
  return info;
}

// ---------------------------------------------------------------------------------------

// The pixel format a set of channel names (sorted, as the file keeps them) is shown as, and
// the file channel of each channel of a pixel (or plane).
PixelFormatEnum format_of_channels(std::vector<std::string> const& sorted,
                                   std::vector<std::string>& order) {
  using V = std::vector<std::string>;
  if (sorted == V{"Y"}) { order = {"Y"}; return VW_PIXEL_GRAY; }
  if (sorted == V{"A", "Y"}) { order = {"Y", "A"}; return VW_PIXEL_GRAYA; }
  if (sorted == V{"B", "G", "R"}) { order = {"R", "G", "B"}; return VW_PIXEL_RGB; }
  if (sorted == V{"A", "B", "G", "R"}) { order = {"R", "G", "B", "A"}; return VW_PIXEL_RGBA; }
  order = sorted;
  return VW_PIXEL_SCALAR;
}

// The channel names of a new file of format f.
std::vector<std::string> channel_names_for(ImageFormat const& f) {
  switch (f.pixel_format) {
    case VW_PIXEL_GRAY: return {"Y"};
    case VW_PIXEL_GRAYA: return {"Y", "A"};
    case VW_PIXEL_RGB: case VW_PIXEL_HSV: case VW_PIXEL_XYZ: return {"R", "G", "B"};
    case VW_PIXEL_RGBA: return {"R", "G", "B", "A"};
    default: break;
  }
  std::size_t const digits = std::to_string(f.planes - 1).size();
  std::vector<std::string> names;
  for (int32 p = 0; p < f.planes; ++p) {
    std::string n = std::to_string(p);
    names.push_back("C" + std::string(digits - n.size(), '0') + n);
  }
  return names;
}

// Imf::OStream over the AtomicFileWriter's FILE*, remembering a failure (OpenEXR's output
// destructors swallow the errors of their last writes).
class FileOStream : public Imf::OStream {
public:
  FileOStream(std::FILE* fp, std::string const& name) : Imf::OStream(name.c_str()), m_fp(fp) {}
  void write(const char c[], int n) override {
    if (n > 0 && std::fwrite(c, 1, std::size_t(n), m_fp) != std::size_t(n)) fail();
  }
  uint64_t tellp() override {
    off_t const pos = ::ftello(m_fp);
    if (pos < 0) fail();
    return uint64_t(pos);
  }
  void seekp(uint64_t pos) override {
    if (::fseeko(m_fp, off_t(pos), SEEK_SET) != 0) fail();
  }
  std::string const& error() const { return m_error; }

private:
  void fail() {
    if (m_error.empty()) m_error = std::strerror(errno);
    throw Iex::IoExc(m_error);
  }
  std::FILE* m_fp;
  std::string m_error;
};

// Imf::IStream over bytes in memory, failing as OpenEXR's own file stream (StdIFStream over
// an ifstream) does, with the same messages: a short read throws "Early end of file" and
// leaves the stream failed, so that later reads throw and seeks do nothing until clear().
class MemoryIStream : public Imf::IStream {
public:
  explicit MemoryIStream(MemorySource const& m)
      : Imf::IStream(m.name().c_str()), m_data(reinterpret_cast<char const*>(m.data())), m_size(m.size()) {}
  bool read(char c[], int n) override {
    if (m_failed) throw Iex::InputExc("Unexpected end of file.");
    uint64_t const avail = m_pos < m_size ? m_size - m_pos : 0;
    uint64_t const got = n > 0 ? std::min<uint64_t>(avail, uint64_t(n)) : 0;
    if (got) std::memcpy(c, m_data + m_pos, std::size_t(got));
    m_pos += got;
    if (n > 0 && got < uint64_t(n)) {
      m_failed = true;
      THROW(Iex::InputExc, "Early end of file: read " << got << " out of " << n << " requested bytes.");
    }
    return true;
  }
  uint64_t tellg() override { return m_failed ? uint64_t(-1) : m_pos; }
  void seekg(uint64_t pos) override {
    if (!m_failed) m_pos = pos;
  }
  void clear() override { m_failed = false; }

private:
  char const* m_data;
  uint64_t m_size, m_pos = 0;
  bool m_failed = false;
};

// Pixel (0, 0) of `data` at file coordinates `origin`, the channels of a pixel interleaved in
// the order of `names` (4 bytes each, or 2 for HALF).
void add_slices(Imf::FrameBuffer& fb, std::vector<std::string> const& names, Imf::PixelType type,
                char* data, Imath::V2i origin, int64 width, int64 height) {
  std::size_t const size = type == Imf::HALF ? 2 : 4;
  std::size_t const xs = size * names.size(), ys = xs * std::size_t(width);
  for (std::size_t c = 0; c < names.size(); ++c)
    fb.insert(names[c], Imf::Slice::Make(type, data + size * c, origin, width, height, xs, ys));
}

} // namespace

// ---------------------------------------------------------------------------------------
// Reading

struct DiskImageResourceOpenEXR::Reader {
  // One open Imf file object; read() borrows one for its whole call.
  struct Handle {
    std::unique_ptr<MemoryIStream> stream;  // reading from memory; outlives the file objects
    std::unique_ptr<Imf::InputFile> scanline;
    std::unique_ptr<Imf::TiledInputFile> tiled;
    Imf::Header const& header() const { return scanline ? scanline->header() : tiled->header(); }
  };
  static constexpr std::size_t max_idle = 4;

  std::string filename;
  std::optional<MemorySource> memory;  // the bytes read from, when not a file
  bool tiled = false;
  Imf::PixelType type = Imf::FLOAT;  // of the decoded buffer
  Imath::Box2i window;
  std::vector<std::string> names;  // file channel of each buffer channel
  std::vector<std::string> sorted_names;
  mutable std::mutex mutex;
  mutable std::vector<std::unique_ptr<Handle>> idle;

  std::unique_ptr<Handle> open(int* part_count = nullptr) const {
    ExrFileInfo const info = check_exr_file(filename, memory ? &*memory : nullptr);
    if (part_count) *part_count = int(info.parts.size());
    auto h = std::make_unique<Handle>();
    try {
      if (memory) {
        h->stream = std::make_unique<MemoryIStream>(*memory);
        if (info.tiled)
          h->tiled = std::make_unique<Imf::TiledInputFile>(*h->stream, Imf::globalThreadCount());
        else
          h->scanline = std::make_unique<Imf::InputFile>(*h->stream, Imf::globalThreadCount());
      } else if (info.tiled) {
        h->tiled = std::make_unique<Imf::TiledInputFile>(filename.c_str(), Imf::globalThreadCount());
      } else {
        h->scanline = std::make_unique<Imf::InputFile>(filename.c_str(), Imf::globalThreadCount());
      }
    } catch (std::exception const& e) {
      bad_file(filename, e.what());
    }
    // The library's reading of the header must agree with the walk's.
    Imf::Header const& hd = h->header();
    ExrPart const& p = info.parts.front();
    Imath::Box2i const& w = hd.dataWindow();
    std::size_t nch = 0;
    for (auto it = hd.channels().begin(); it != hd.channels().end(); ++it) ++nch;
    if (w.min.x != p.xmin || w.min.y != p.ymin || w.max.x != p.xmax || w.max.y != p.ymax ||
        nch != p.channels.size())
      bad_file(filename, "inconsistent header");
    return h;
  }
  std::unique_ptr<Handle> borrow() const {
    {
      std::lock_guard lock(mutex);
      if (!idle.empty()) {
        auto h = std::move(idle.back());
        idle.pop_back();
        return h;
      }
    }
    auto h = open();
    std::vector<std::string> now;
    for (auto it = h->header().channels().begin(); it != h->header().channels().end(); ++it)
      now.push_back(it.name());
    if (h->header().dataWindow() != window || now != sorted_names)
      bad_file(filename, "the file changed while open");
    return h;
  }
  void give_back(std::unique_ptr<Handle> h) const {
    std::lock_guard lock(mutex);
    if (idle.size() < max_idle) idle.push_back(std::move(h));
  }
};

DiskImageResourceOpenEXR::DiskImageResourceOpenEXR(std::string const& filename)
    : DiskImageResource(filename), m_reader(std::make_unique<Reader>()) {
  m_reader->filename = filename;
  open_reader();
}

DiskImageResourceOpenEXR::DiskImageResourceOpenEXR(MemorySource const& source)
    : DiskImageResource(source.name()), m_reader(std::make_unique<Reader>()) {
  m_reader->filename = source.name();
  m_reader->memory = source;
  open_reader();
}

void DiskImageResourceOpenEXR::open_reader() {
  Reader& r = *m_reader;
  auto h = r.open(&m_part_count);
  Imf::Header const& hd = h->header();
  r.tiled = m_tiled = bool(h->tiled);
  r.window = hd.dataWindow();
  bool all_uint = true;
  for (auto it = hd.channels().begin(); it != hd.channels().end(); ++it) {
    r.sorted_names.push_back(it.name());
    if (it.channel().type != Imf::UINT) all_uint = false;
  }
  r.type = all_uint ? Imf::UINT : Imf::FLOAT;
  m_format.pixel_format = format_of_channels(r.sorted_names, r.names);
  m_format.planes = m_format.pixel_format == VW_PIXEL_SCALAR ? int32(r.names.size()) : 1;
  m_format.channel_type = all_uint ? VW_CHANNEL_UINT32 : VW_CHANNEL_FLOAT32;
  m_format.cols = r.window.max.x - r.window.min.x + 1;
  m_format.rows = r.window.max.y - r.window.min.y + 1;
  m_channel_names = r.names;
  m_origin = Vector2i(r.window.min.x, r.window.min.y);
  if (m_tiled) {
    unsigned const tx = h->tiled->tileXSize(), ty = h->tiled->tileYSize();
    m_tile_size = Vector2i(int32(tx), int32(ty));
  } else {
    int const lines = lines_per_chunk(int(hd.compression()));
    m_tile_size = Vector2i(cols(), std::min(rows(), lines * int(ceil_div(64, uint64(lines)))));
  }
  r.give_back(std::move(h));
}

DiskImageResourceOpenEXR::~DiskImageResourceOpenEXR() = default;

Vector2i DiskImageResourceOpenEXR::native_block_size() const {
  return m_reader ? m_tile_size : Vector2i(cols(), rows());
}

Vector2i DiskImageResourceOpenEXR::block_write_size() const {
  return (!m_reader && m_tiled) ? m_tile_size : Vector2i(cols(), rows());
}

void DiskImageResourceOpenEXR::check_read_region(BBox2i const& bbox) const {
  if (!m_reader)
    vw_throw(ArgumentErr() << "OpenEXR file \"" << m_filename
                           << "\" was created for writing; open it to read");
  if (bbox.width() < 0 || bbox.height() < 0 || bbox.min()(0) < 0 || bbox.min()(1) < 0 ||
      bbox.max()(0) > cols() || bbox.max()(1) > rows())
    vw_throw(ArgumentErr() << "OpenEXR file \"" << m_filename << "\": read region " << bbox
                           << " outside the " << cols() << "x" << rows() << " image");
}

void DiskImageResourceOpenEXR::read(ImageBuffer const& dst, BBox2i const& bbox) const {
  check_read_region(bbox);
  if (dst.cols() != bbox.width() || dst.rows() != bbox.height() || dst.planes() != planes())
    vw_throw(ArgumentErr() << "OpenEXR file \"" << m_filename << "\": the buffer is "
                           << dst.cols() << "x" << dst.rows() << "x" << dst.planes() << ", the region "
                           << bbox.width() << "x" << bbox.height() << "x" << planes());
  if (bbox.width() == 0 || bbox.height() == 0) return;
  Reader const& r = *m_reader;
  std::size_t const nch = r.names.size(), px = 4 * nch;
  // The region decoded: whole tiles, or full-width rows, covering bbox.
  int32 x0 = 0, x1 = cols(), y0 = bbox.min()(1), y1 = bbox.max()(1);
  int tx0 = 0, tx1 = 0, ty0 = 0, ty1 = 0;
  if (r.tiled) {
    int32 const tw = m_tile_size(0), th = m_tile_size(1);
    tx0 = bbox.min()(0) / tw;
    tx1 = (bbox.max()(0) - 1) / tw;
    ty0 = bbox.min()(1) / th;
    ty1 = (bbox.max()(1) - 1) / th;
    x0 = tx0 * tw;
    x1 = int32(std::min<int64>(cols(), int64(tx1 + 1) * tw));
    y0 = ty0 * th;
    y1 = int32(std::min<int64>(rows(), int64(ty1 + 1) * th));
  }
  int64 const width = x1 - x0, height = y1 - y0;
  std::vector<uint32> pixels(std::size_t(width) * std::size_t(height) * nch);
  char* data = reinterpret_cast<char*>(pixels.data());
  Imf::FrameBuffer fb;
  add_slices(fb, r.names, r.type, data, Imath::V2i(r.window.min.x + x0, r.window.min.y + y0),
             width, height);
  auto h = r.borrow();
  try {
    if (r.tiled) {
      h->tiled->setFrameBuffer(fb);
      h->tiled->readTiles(tx0, tx1, ty0, ty1);
    } else {
      h->scanline->setFrameBuffer(fb);
      h->scanline->readPixels(r.window.min.y + y0, r.window.min.y + y1 - 1);
    }
  } catch (std::exception const& e) {
    bad_file(m_filename, e.what());
  }
  r.give_back(std::move(h));
  ImageFormat f = m_format;
  f.cols = bbox.width();
  f.rows = bbox.height();
  std::ptrdiff_t const rstride = std::ptrdiff_t(px) * width;
  ImageBuffer src(data + (bbox.min()(1) - y0) * rstride + std::ptrdiff_t(bbox.min()(0) - x0) * std::ptrdiff_t(px),
                  f, std::ptrdiff_t(px), rstride, m_format.pixel_format == VW_PIXEL_SCALAR ? 4 : rstride * height);
  convert(dst, src, read_conversion(dst));
}

// ---------------------------------------------------------------------------------------
// Writing

struct DiskImageResourceOpenEXR::Writer {
  // Declared so that the Imf file goes first, then the stream, then the temporary file.
  AtomicFileWriter out;
  FileOStream stream;
  std::unique_ptr<Imf::OutputFile> scanline;
  std::unique_ptr<Imf::TiledOutputFile> tiled;
  Imf::PixelType type = Imf::FLOAT;
  int32 next_row = 0;           // scanline files
  std::vector<bool> tile_done;  // tiled files, row-major over the tile grid
  uint64 tiles_left = 0;
  int tiles_x = 0;

  explicit Writer(std::string const& filename)
      : out(filename, "OpenEXR"), stream(out.file(), filename) {}
  void close_library() {
    scanline.reset();
    tiled.reset();
  }
};

DiskImageResourceOpenEXR::DiskImageResourceOpenEXR(std::string const& filename,
                                                   ImageFormat const& format,
                                                   ImageWriteOptions const& options)
    : DiskImageResource(filename) {
  auto bad = [&](std::string const& why) {
    vw_throw(ArgumentErr() << "OpenEXR file \"" << filename << "\": " << why);
  };
  if (format.cols <= 0 || format.rows <= 0 || uint64(format.cols) * uint64(format.rows) > max_pixels)
    bad("cannot create a " + std::to_string(format.cols) + "x" + std::to_string(format.rows) + " image");
  m_format = format;
  if (is_generic_pixel_format(format.pixel_format) && format.planes == 1) {
    // Generic pixels (Vector<T,N>): one channel C0.. per channel, read back as planes.
    m_format.pixel_format = VW_PIXEL_SCALAR;
    m_format.planes = num_channels(format.pixel_format);
  }
  switch (m_format.pixel_format) {
    case VW_PIXEL_SCALAR:
      if (m_format.planes < 1 || m_format.planes > max_channels)
        bad("cannot hold " + std::to_string(m_format.planes) + " planes");
      if (m_format.planes == 1) m_format.pixel_format = VW_PIXEL_GRAY;
      break;
    case VW_PIXEL_GRAY: case VW_PIXEL_GRAYA: case VW_PIXEL_RGB: case VW_PIXEL_RGBA:
    case VW_PIXEL_HSV: case VW_PIXEL_XYZ:
      if (format.planes != 1)
        bad("cannot hold " + std::to_string(format.planes) + " planes of " +
            pixel_format_name(format.pixel_format) + " pixels");
      break;
    default:
      bad(std::string("unsupported pixel format ") + pixel_format_name(format.pixel_format));
  }
  if (format.channel_type == VW_CHANNEL_UNKNOWN) bad("unknown channel type");
  m_format.channel_type = format.channel_type == VW_CHANNEL_UINT32 ? VW_CHANNEL_UINT32 : VW_CHANNEL_FLOAT32;
  m_channel_names = channel_names_for(m_format);

  std::string name = options.compression;
  for (char& c : name) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (name.empty() || name == "zip") m_compression = Imf::ZIP_COMPRESSION;
  else if (name == "none") m_compression = Imf::NO_COMPRESSION;
  else if (name == "rle") m_compression = Imf::RLE_COMPRESSION;
  else if (name == "zips") m_compression = Imf::ZIPS_COMPRESSION;
  else if (name == "piz") m_compression = Imf::PIZ_COMPRESSION;
  else bad("unknown compression \"" + options.compression + "\" (none, rle, zips, zip or piz)");
  if (options.compression_level < -1 || options.compression_level > 9)
    bad("compression level " + std::to_string(options.compression_level) + " is not in 0..9");
  m_zip_level = options.compression_level;

  uint64 const pixel_bytes = 4 * m_channel_names.size();
  m_tiled = options.tiled;
  if (m_tiled) {
    Vector2i const b = options.block_size;
    if (b(0) <= 0 || b(1) <= 0 || uint64(b(0)) * uint64(b(1)) > max_chunk_bytes / pixel_bytes)
      bad("invalid tile size " + std::to_string(b(0)) + "x" + std::to_string(b(1)));
    // Tiles larger than the image would only waste memory in the reader.
    m_tile_size = Vector2i(std::min(b(0), format.cols), std::min(b(1), format.rows));
  } else {
    m_tile_size = Vector2i(format.cols, format.rows);
    if (uint64(format.cols) * uint64(lines_per_chunk(m_compression)) > max_chunk_bytes / pixel_bytes)
      bad("rows of " + std::to_string(format.cols) + " pixels are too wide for a scanline file; write it tiled");
  }
}

void DiskImageResourceOpenEXR::set_half(bool half) {
  if (m_reader || m_writer || m_committed || m_writer_failed)
    vw_throw(ArgumentErr() << "OpenEXR file \"" << m_filename
                           << "\": set_half() only before the first write of a new file");
  m_half = half;
}

void DiskImageResourceOpenEXR::start_writing() {
  auto w = std::make_unique<Writer>(m_filename);
  w->type = m_format.channel_type == VW_CHANNEL_UINT32 ? Imf::UINT : m_half ? Imf::HALF : Imf::FLOAT;
  try {
    Imf::Header header(cols(), rows());
    header.compression() = Imf::Compression(m_compression);
    if (m_zip_level >= 0) header.zipCompressionLevel() = m_zip_level;
    for (auto const& n : m_channel_names) header.channels().insert(n, Imf::Channel(w->type));
    if (m_tiled) {
      header.setTileDescription(Imf::TileDescription(unsigned(m_tile_size(0)), unsigned(m_tile_size(1)), Imf::ONE_LEVEL));
      header.lineOrder() = Imf::RANDOM_Y;
      w->tiled = std::make_unique<Imf::TiledOutputFile>(w->stream, header, Imf::globalThreadCount());
      w->tiles_x = w->tiled->numXTiles(0);
      w->tiles_left = uint64(w->tiles_x) * uint64(w->tiled->numYTiles(0));
      w->tile_done.assign(std::size_t(w->tiles_left), false);
    } else {
      w->scanline = std::make_unique<Imf::OutputFile>(w->stream, header, Imf::globalThreadCount());
    }
  } catch (std::exception const& e) {
    w->close_library();
    w->out.fail(e.what());
  }
  m_writer = std::move(w);
}

void DiskImageResourceOpenEXR::fail_writing(std::string const& reason) {
  auto w = std::move(m_writer);
  m_writer_failed = true;
  w->close_library();
  w->out.fail(reason);
}

void DiskImageResourceOpenEXR::finish_writing() {
  Writer& w = *m_writer;
  w.close_library();  // writes the chunk offset table
  if (!w.stream.error().empty()) fail_writing(w.stream.error());
  {
    detail::ScopeFail drop([&] {
      m_writer.reset();
      m_writer_failed = true;
    });
    w.out.commit();
  }
  m_writer.reset();
  m_committed = true;
}

void DiskImageResourceOpenEXR::write(ImageBuffer const& src, BBox2i const& bbox) {
  auto bad = [&](std::string const& why) {
    vw_throw(ArgumentErr() << "OpenEXR file \"" << m_filename << "\": " << why);
  };
  if (m_reader) bad("opened for reading, not writing");
  if (m_committed) bad("the image is already complete");
  if (m_writer_failed) vw_throw(IOErr() << "OpenEXR file \"" << m_filename << "\": an earlier write failed");
  if (bbox.width() <= 0 || bbox.height() <= 0 || bbox.min()(0) < 0 || bbox.min()(1) < 0 ||
      bbox.max()(0) > cols() || bbox.max()(1) > rows())
    bad("write region outside the image");
  if (src.cols() != bbox.width() || src.rows() != bbox.height())
    bad("the buffer is not the size of the write region");
  int32 const tw = m_tile_size(0), th = m_tile_size(1);
  if (m_tiled) {
    bool const aligned = bbox.min()(0) % tw == 0 && bbox.min()(1) % th == 0 &&
                         (bbox.max()(0) % tw == 0 || bbox.max()(0) == cols()) &&
                         (bbox.max()(1) % th == 0 || bbox.max()(1) == rows());
    if (!aligned) bad("write region is not aligned to the tiles");
  } else if (bbox.min()(0) != 0 || bbox.width() != cols() ||
             bbox.min()(1) != (m_writer ? m_writer->next_row : 0)) {
    bad("scanline files are written in full-width bands from the top down");
  }
  // Convert first: an incompatible buffer leaves the file as it was.
  std::size_t const px = 4 * m_channel_names.size();
  std::vector<uint32> pixels(std::size_t(bbox.width()) * std::size_t(bbox.height()) * m_channel_names.size());
  char* data = reinterpret_cast<char*>(pixels.data());
  ImageFormat f = m_format;
  f.cols = bbox.width();
  f.rows = bbox.height();
  std::ptrdiff_t const rstride = std::ptrdiff_t(px) * bbox.width();
  convert(ImageBuffer(data, f, std::ptrdiff_t(px), rstride,
                      f.pixel_format == VW_PIXEL_SCALAR ? 4 : rstride * bbox.height()),
          src, write_conversion(src));

  if (!m_writer) start_writing();
  Writer& w = *m_writer;
  int const tx0 = bbox.min()(0) / tw, ty0 = bbox.min()(1) / th;
  int const tx1 = (bbox.max()(0) - 1) / tw, ty1 = (bbox.max()(1) - 1) / th;
  if (m_tiled)
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx)
        if (w.tile_done[std::size_t(ty) * std::size_t(w.tiles_x) + std::size_t(tx)])
          bad("tile " + std::to_string(tx) + "," + std::to_string(ty) + " was already written");
  // Imf converts pixel types when reading but not when writing: halves are made here.
  std::vector<Imath::half> halves;
  if (w.type == Imf::HALF) {
    float const* values = reinterpret_cast<float const*>(data);
    halves.resize(pixels.size());
    for (std::size_t i = 0; i < halves.size(); ++i) halves[i] = Imath::half(values[i]);
  }
  Imf::FrameBuffer fb;
  add_slices(fb, m_channel_names, w.type,
             halves.empty() ? data : reinterpret_cast<char*>(halves.data()),
             Imath::V2i(bbox.min()(0), bbox.min()(1)), bbox.width(), bbox.height());
  try {
    if (m_tiled) {
      w.tiled->setFrameBuffer(fb);
      w.tiled->writeTiles(tx0, tx1, ty0, ty1);
    } else {
      w.scanline->setFrameBuffer(fb);
      w.scanline->writePixels(bbox.height());
    }
  } catch (std::exception const& e) {
    fail_writing(e.what());
  }
  bool complete = false;
  if (m_tiled) {
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx)
        w.tile_done[std::size_t(ty) * std::size_t(w.tiles_x) + std::size_t(tx)] = true;
    w.tiles_left -= uint64(tx1 - tx0 + 1) * uint64(ty1 - ty0 + 1);
    complete = w.tiles_left == 0;
  } else {
    w.next_row += bbox.height();
    complete = w.next_row == rows();
  }
  if (complete) finish_writing();
}

void DiskImageResourceOpenEXR::flush() {
  if (m_reader || m_committed) return;
  std::string missing;
  if (m_writer_failed) missing = "an earlier write failed";
  else if (!m_writer) missing = "nothing was written";
  else if (m_tiled) missing = std::to_string(m_writer->tiles_left) + " of " +
                              std::to_string(m_writer->tile_done.size()) + " tiles were not written";
  else missing = "rows " + std::to_string(m_writer->next_row) + ".." + std::to_string(rows() - 1) +
                 " were not written";
  vw_throw(IOErr() << "OpenEXR file \"" << m_filename << "\" is incomplete: " << missing);
}

std::unique_ptr<DiskImageResource> DiskImageResourceOpenEXR::construct_open(std::string const& filename) {
  return std::make_unique<DiskImageResourceOpenEXR>(filename);
}

std::unique_ptr<DiskImageResource> DiskImageResourceOpenEXR::construct_open_memory(MemorySource const& source) {
  return std::make_unique<DiskImageResourceOpenEXR>(source);
}

std::unique_ptr<DiskImageResource> DiskImageResourceOpenEXR::construct_create(std::string const& filename,
                                                                              ImageFormat const& format,
                                                                              ImageWriteOptions const& options) {
  return std::make_unique<DiskImageResourceOpenEXR>(filename, format, options);
}

} // namespace vw
