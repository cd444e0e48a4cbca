// Fuzz target: any bytes read as a .vwip file either throw vw::IOErr or give points that
// encode back to exactly those bytes (u64 count, then the records).
#include <vw/Core/Exception.h>
#include <vw/InterestPoint/detail/PointFiles.h>

#include "FuzzPointFile.h"

#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<vw::ip::InterestPoint> points;
  try {
    points = vw::ip::detail::parse_binary_ip_file(data, size, "fuzz_input.vwip");
  } catch (vw::IOErr const&) {
    return 0;  // malformed input must be reported as an IOErr, and is
  }
  std::vector<uint8_t> again;
  vw::fuzz::put_field(again, uint64_t(points.size()));
  for (auto const& p : points) vw::fuzz::put_record(again, p);
  vw::fuzz::check(again.size() == size && (size == 0 || std::memcmp(again.data(), data, size) == 0));
  return 0;
}
