// For the point file fuzz targets: an encoder of the binary record layout of
// <vw/InterestPoint/InterestData.h>, written here from the module notes independently of the
// library's writer, so that a target can check that a file the reader accepted encodes back
// to exactly its bytes (the layout has one encoding per set of points).
#ifndef VW_FUZZ_FUZZPOINTFILE_H
#define VW_FUZZ_FUZZPOINTFILE_H

#include <vw/InterestPoint/InterestData.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace vw::fuzz {

inline void check(bool condition) {
  if (!condition) std::abort();
}

template <class T> void put_field(std::vector<uint8_t>& out, T v) {
  uint8_t b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // the fuzz builds run on little-endian hosts
  out.insert(out.end(), b, b + sizeof(T));
}

/// 45 + 4n bytes: x, y, ix, iy, orientation, scale, interest, polarity, octave, scale_lvl, n, values.
inline void put_record(std::vector<uint8_t>& out, vw::ip::InterestPoint const& p) {
  put_field(out, p.x), put_field(out, p.y), put_field(out, p.ix), put_field(out, p.iy);
  put_field(out, p.orientation), put_field(out, p.scale), put_field(out, p.interest);
  put_field(out, uint8_t(p.polarity ? 1 : 0)), put_field(out, p.octave), put_field(out, p.scale_lvl);
  put_field(out, uint64_t(p.size()));
  for (float v : p) put_field(out, v);
}

} // namespace vw::fuzz

#endif // VW_FUZZ_FUZZPOINTFILE_H
