// The interest point record's printing and its files: .vwip and .match (binary, the layout of
// InterestData.h) and Lowe's ASCII .key. Files are read whole into memory and parsed there
// (detail/PointFiles.h); writers fill a buffer field by field and write it in large pieces.
#include <vw/InterestPoint/InterestData.h>
#include <vw/InterestPoint/detail/PointFiles.h>

#include <vw/Core/Exception.h>
#include <vw/FileIO/detail/AtomicFile.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <ostream>

#include <sys/stat.h>

namespace vw::ip {

std::ostream& operator<<(std::ostream& os, InterestPoint const& point) {
  return os << '(' << point.x << ", " << point.y << ") scale " << point.scale << " orientation "
            << point.orientation << " interest " << point.interest;
}

namespace {

constexpr std::size_t record_header_bytes = 45;  // a record without its descriptor

// ---- Little-endian fields -------------------------------------------------------------

template <class T> T from_little_endian(T v) {
  if constexpr (std::endian::native == std::endian::big) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    std::reverse(b, b + sizeof(T));
    std::memcpy(&v, b, sizeof(T));
  }
  return v;
}

/// Appends fields to a buffer, flushing it to the file when it grows past a few megabytes.
class RecordWriter {
public:
  explicit RecordWriter(AtomicFileWriter& out) : m_out(out) { m_buf.reserve(chunk + 4096); }
  template <class T> void put(T v) {
    v = from_little_endian(v);  // the swap is its own inverse
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    m_buf.insert(m_buf.end(), b, b + sizeof(T));
  }
  void put_record(InterestPoint const& p) {
    put(p.x), put(p.y), put(p.ix), put(p.iy), put(p.orientation), put(p.scale), put(p.interest);
    put(uint8(p.polarity ? 1 : 0)), put(p.octave), put(p.scale_lvl), put(uint64(p.size()));
    if constexpr (std::endian::native == std::endian::little) {
      auto const* b = reinterpret_cast<unsigned char const*>(p.descriptor.data());
      m_buf.insert(m_buf.end(), b, b + 4 * p.size());
    } else {
      for (float v : p) put(v);
    }
    if (m_buf.size() >= chunk) flush();
  }
  void flush() {
    if (!m_buf.empty() && std::fwrite(m_buf.data(), 1, m_buf.size(), m_out.file()) != m_buf.size())
      m_out.fail(std::strerror(errno));
    m_buf.clear();
  }

private:
  static constexpr std::size_t chunk = 4 << 20;
  AtomicFileWriter& m_out;
  std::vector<unsigned char> m_buf;
};

/// Reads fields from the bytes of a file, with the checks that make a lying file an IOErr.
class RecordReader {
public:
  RecordReader(unsigned char const* data, std::size_t size, std::string const& name, char const* kind)
    : m_data(data), m_size(size), m_name(name), m_kind(kind) {}

  [[noreturn]] void fail(std::string const& reason) const {
    vw_throw(IOErr() << "Invalid " << m_kind << " file \"" << m_name << "\": " << reason);
  }
  std::size_t remaining() const { return m_size - m_pos; }

  template <class T> T get(char const* what) {
    if (remaining() < sizeof(T))
      fail(std::string("truncated: it ends inside ") + what + " at byte " + std::to_string(m_pos));
    T v;
    std::memcpy(&v, m_data + m_pos, sizeof(T));
    m_pos += sizeof(T);
    return from_little_endian(v);
  }

  /// A point count; IOErr when that many records (45 bytes at least) cannot fit in the rest.
  uint64 get_count(char const* what) {
    uint64 const n = get<uint64>(what);
    uint64 const room = remaining() / record_header_bytes;
    if (n > room)
      fail(std::string(what) + " claims " + std::to_string(n) + " points, but the file has room for at most " +
           std::to_string(room) + " (" + std::to_string(m_size) + " bytes)");
    return n;
  }

  InterestPoint get_record(uint64 k) {
    std::string const which = "record " + std::to_string(k);
    if (remaining() < record_header_bytes)
      fail("truncated: " + which + " needs " + std::to_string(record_header_bytes) + " bytes at byte " +
           std::to_string(m_pos) + ", " + std::to_string(remaining()) + " left");
    InterestPoint p;
    p.x = get<float>("x"), p.y = get<float>("y");
    p.ix = get<int32>("ix"), p.iy = get<int32>("iy");
    p.orientation = get<float>("orientation"), p.scale = get<float>("scale");
    p.interest = get<float>("interest");
    uint8 const polarity = get<uint8>("polarity");
    if (polarity > 1) fail(which + " has polarity byte " + std::to_string(polarity) + ", not 0 or 1");
    p.polarity = polarity == 1;
    p.octave = get<uint32>("octave"), p.scale_lvl = get<uint32>("scale_lvl");
    uint64 const n = get<uint64>("descriptor length");
    if (n > detail::max_descriptor_length)
      fail(which + " claims a descriptor of " + std::to_string(n) + " values (at most " +
           std::to_string(detail::max_descriptor_length) + " are accepted)");
    if (n * 4 > remaining())
      fail("truncated: " + which + " claims a descriptor of " + std::to_string(n) + " values, " +
           std::to_string(remaining()) + " bytes left");
    p.descriptor.set_size(n);
    if constexpr (std::endian::native == std::endian::little) {
      if (n > 0) std::memcpy(p.descriptor.data(), m_data + m_pos, 4 * n);
      m_pos += 4 * n;
    } else {
      for (float& v : p) v = get<float>("descriptor");
    }
    return p;
  }

  void get_records(uint64 n, std::vector<InterestPoint>& out) {
    out.clear();
    out.reserve(n);  // n was checked against the file's size
    for (uint64 k = 0; k < n; ++k) out.push_back(get_record(k));
  }

  void expect_end() const {
    if (remaining() != 0)
      fail(std::to_string(remaining()) + " bytes of trailing data after the last record (at byte " +
           std::to_string(m_pos) + ")");
  }

private:
  unsigned char const* m_data;
  std::size_t m_size, m_pos = 0;
  std::string const& m_name;
  char const* m_kind;
};

/// The whole file, or IOErr "Unable to open <kind> file "<name>": <reason>".
std::string load_file(std::string const& name, char const* kind) {
  std::FILE* fp = std::fopen(name.c_str(), "rb");
  auto const fail = [&](char const* reason) {
    if (fp) std::fclose(fp);
    vw_throw(IOErr() << "Unable to read " << kind << " file \"" << name << "\": " << reason);
  };
  if (!fp) fail(std::strerror(errno));
  struct stat st;
  if (::fstat(::fileno(fp), &st) != 0) fail(std::strerror(errno));
  if (S_ISDIR(st.st_mode)) fail("it is a directory");
  if (!S_ISREG(st.st_mode)) fail("not a regular file");
  std::string bytes(std::size_t(st.st_size), '\0');
  if (!bytes.empty() && std::fread(bytes.data(), 1, bytes.size(), fp) != bytes.size())
    fail(std::ferror(fp) ? std::strerror(errno) : "the file shrank while it was read");
  std::fclose(fp);
  return bytes;
}

template <class Points> void write_ip_file(std::string const& file, Points const& points) {
  AtomicFileWriter out(file, ".vwip");
  RecordWriter w(out);
  w.put(uint64(points.size()));
  for (InterestPoint const& p : points) w.put_record(p);
  w.flush();
  out.commit();
}

template <class Points> void write_match_file(std::string const& file, Points const& ip1, Points const& ip2) {
  if (ip1.size() != ip2.size())
    vw_throw(ArgumentErr() << "write_binary_match_file(\"" << file << "\"): the lists of matched points differ in length ("
                           << ip1.size() << " and " << ip2.size() << ")");
  AtomicFileWriter out(file, ".match");
  RecordWriter w(out);
  w.put(uint64(ip1.size())), w.put(uint64(ip2.size()));
  for (InterestPoint const& p : ip1) w.put_record(p);
  for (InterestPoint const& p : ip2) w.put_record(p);
  w.flush();
  out.commit();
}

// ---- Lowe .key --------------------------------------------------------------------------

template <class Points> void write_key_file(std::string const& file, Points const& points) {
  if (points.empty())
    vw_throw(IOErr() << "Unable to write .key file \"" << file << "\": there are no interest points");
  std::size_t const dims = points.begin()->size();
  for (InterestPoint const& p : points)
    if (p.size() != dims)
      vw_throw(ArgumentErr() << "write_lowe_ascii_ip_file(\"" << file << "\"): descriptors differ in length ("
                             << dims << " and " << p.size() << ")");
  AtomicFileWriter out(file, ".key");
  std::string text;
  text.reserve(1 << 20);
  char buf[256];  // four floats in %.2f: at most 4 x 48 characters
  auto const flush = [&] {
    if (!text.empty() && std::fwrite(text.data(), 1, text.size(), out.file()) != text.size())
      out.fail(std::strerror(errno));
    text.clear();
  };
  text.append(buf, std::size_t(std::snprintf(buf, sizeof buf, "%zu %zu\n", points.size(), dims)));
  for (InterestPoint const& p : points) {
    // Wrapped to [-pi, pi], leaving alone what already prints in it ("3.142" for pi): a file
    // read back then writes the same text again.
    double ori = double(p.orientation);
    if (!(std::abs(ori) < 3.1425)) ori = std::remainder(ori, 2 * std::numbers::pi);
    int const n = std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f %.3f", double(p.y), double(p.x), double(p.scale), ori);
    text.append(buf, std::size_t(std::clamp(n, 0, int(sizeof buf) - 1)));
    for (std::size_t i = 0; i < dims; ++i) {
      if (i % 20 == 0) text += '\n';
      float const scaled = std::floor(p.descriptor[i] * 255.0f);
      int const v = scaled >= 255.0f ? 255 : scaled > 0.0f ? int(scaled) : 0;  // NaN -> 0
      text += ' ';
      auto const [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
      text.append(buf, end);
    }
    text += '\n';
    if (text.size() >= (1 << 20)) flush();
  }
  flush();
  out.commit();
}

/// Whitespace-separated tokens of a .key, with the messages of a bad one.
class KeyTokens {
public:
  KeyTokens(std::string_view text, std::string const& name) : m_text(text), m_name(name) {}
  [[noreturn]] void fail(std::string const& reason) const {
    vw_throw(IOErr() << "Invalid .key file \"" << m_name << "\": " << reason);
  }
  std::string_view next(char const* what) {
    skip_space();
    std::size_t const start = m_pos;
    while (m_pos < m_text.size() && !is_space(m_text[m_pos])) ++m_pos;
    if (start == m_pos) fail(std::string("truncated: it ends before ") + what);
    return m_text.substr(start, m_pos - start);
  }
  template <class T> T number(char const* what) {
    std::string_view const t = next(what);
    T v{};
    auto const [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size())
      fail(std::string("\"") + std::string(t.substr(0, 40)) + "\" is not a valid " + what);
    return v;
  }
  bool at_end() {
    skip_space();
    return m_pos == m_text.size();
  }
  std::size_t size() const { return m_text.size(); }

private:
  static bool is_space(char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r'; }
  void skip_space() {
    while (m_pos < m_text.size() && is_space(m_text[m_pos])) ++m_pos;
  }
  std::string_view m_text;
  std::string const& m_name;
  std::size_t m_pos = 0;
};

} // namespace

namespace detail {

std::vector<InterestPoint> parse_binary_ip_file(unsigned char const* data, std::size_t size,
                                                std::string const& name) {
  RecordReader r(data, size, name, ".vwip");
  uint64 const n = r.get_count("the point count");
  std::vector<InterestPoint> points;
  r.get_records(n, points);
  r.expect_end();
  return points;
}

void parse_binary_match_file(unsigned char const* data, std::size_t size, std::string const& name,
                             std::vector<InterestPoint>& ip1, std::vector<InterestPoint>& ip2) {
  RecordReader r(data, size, name, ".match");
  uint64 const n1 = r.get<uint64>("the first point count");
  uint64 const n2 = r.get<uint64>("the second point count");
  if (n1 != n2)
    r.fail("the point counts of the two images differ (" + std::to_string(n1) + " and " + std::to_string(n2) + ")");
  uint64 const room = r.remaining() / record_header_bytes;
  if (n1 > room / 2)
    r.fail("the point counts claim 2 x " + std::to_string(n1) + " points, but the file has room for at most " +
           std::to_string(room) + " (" + std::to_string(size) + " bytes)");
  std::vector<InterestPoint> a, b;
  r.get_records(n1, a);
  r.get_records(n2, b);
  r.expect_end();
  ip1 = std::move(a), ip2 = std::move(b);
}

std::vector<InterestPoint> parse_lowe_ascii_ip_file(std::string_view text, std::string const& name) {
  KeyTokens t(text, name);
  auto const n = t.number<uint64>("point count");
  auto const dims = t.number<uint64>("descriptor length");
  if (dims > max_descriptor_length)
    t.fail("it claims descriptors of " + std::to_string(dims) + " values (at most " +
           std::to_string(max_descriptor_length) + " are accepted)");
  // A point takes at least 8 characters ("y x s o" and their spaces), and 2 per value.
  uint64 const room = t.size() / (8 + 2 * dims);
  if (n > room)
    t.fail("it claims " + std::to_string(n) + " points, but its " + std::to_string(t.size()) +
           " bytes have room for at most " + std::to_string(room));
  std::vector<InterestPoint> points;
  points.reserve(n);
  for (uint64 k = 0; k < n; ++k) {
    float const y = t.number<float>("y"), x = t.number<float>("x");
    float const scale = t.number<float>("scale"), ori = t.number<float>("orientation");
    InterestPoint p(x, y, scale, 0, ori);
    p.descriptor.set_size(dims);
    for (float& v : p) {
      int const k8 = t.number<int>("descriptor value");
      if (k8 < 0 || k8 > 255)
        t.fail("point " + std::to_string(k) + " has descriptor value " + std::to_string(k8) + ", outside 0..255");
      v = (float(k8) + 0.5f) / 255.0f;
    }
    points.push_back(std::move(p));
  }
  if (!t.at_end()) t.fail("trailing data after the last of its " + std::to_string(n) + " points");
  return points;
}

} // namespace detail

void write_binary_ip_file(std::string const& file, std::vector<InterestPoint> const& points) {
  write_ip_file(file, points);
}
void write_binary_ip_file(std::string const& file, InterestPointList const& points) { write_ip_file(file, points); }

std::vector<InterestPoint> read_binary_ip_file(std::string const& file) {
  std::string const bytes = load_file(file, ".vwip");
  return detail::parse_binary_ip_file(reinterpret_cast<unsigned char const*>(bytes.data()), bytes.size(), file);
}

void write_binary_match_file(std::string const& file, std::vector<InterestPoint> const& ip1,
                             std::vector<InterestPoint> const& ip2) {
  write_match_file(file, ip1, ip2);
}
void write_binary_match_file(std::string const& file, InterestPointList const& ip1, InterestPointList const& ip2) {
  write_match_file(file, ip1, ip2);
}

void read_binary_match_file(std::string const& file, std::vector<InterestPoint>& ip1,
                            std::vector<InterestPoint>& ip2) {
  std::string const bytes = load_file(file, ".match");
  detail::parse_binary_match_file(reinterpret_cast<unsigned char const*>(bytes.data()), bytes.size(), file, ip1, ip2);
}

void write_lowe_ascii_ip_file(std::string const& file, std::vector<InterestPoint> const& points) {
  write_key_file(file, points);
}
void write_lowe_ascii_ip_file(std::string const& file, InterestPointList const& points) {
  write_key_file(file, points);
}

std::vector<InterestPoint> read_lowe_ascii_ip_file(std::string const& file) {
  std::string const text = load_file(file, ".key");
  return detail::parse_lowe_ascii_ip_file(text, file);
}

namespace {
template <class Points> std::vector<Vector3> to_vectors(Points const& points) {
  std::vector<Vector3> out;
  out.reserve(points.size());
  for (InterestPoint const& p : points) out.emplace_back(p.x, p.y, 1.0);
  return out;
}
} // namespace

std::vector<Vector3> iplist_to_vectorlist(std::vector<InterestPoint> const& points) { return to_vectors(points); }
std::vector<Vector3> iplist_to_vectorlist(InterestPointList const& points) { return to_vectors(points); }

std::vector<InterestPoint> vectorlist_to_iplist(std::vector<Vector3> const& points) {
  std::vector<InterestPoint> out;
  out.reserve(points.size());
  for (Vector3 const& v : points) {
    double const w = v[2] == 0 ? 1.0 : v[2];
    out.emplace_back(float(v[0] / w), float(v[1] / w));
  }
  return out;
}

} // namespace vw::ip
