// Fuzz target: any bytes read as a .match file either throw vw::IOErr or give two equally
// long point lists that encode back to exactly those bytes (u64 N1, u64 N2, the records).
#include <vw/Core/Exception.h>
#include <vw/InterestPoint/detail/PointFiles.h>

#include "FuzzPointFile.h"

#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<vw::ip::InterestPoint> ip1, ip2;
  try {
    vw::ip::detail::parse_binary_match_file(data, size, "fuzz_input.match", ip1, ip2);
  } catch (vw::IOErr const&) {
    return 0;
  }
  vw::fuzz::check(ip1.size() == ip2.size());
  std::vector<uint8_t> again;
  vw::fuzz::put_field(again, uint64_t(ip1.size())), vw::fuzz::put_field(again, uint64_t(ip2.size()));
  for (auto const& p : ip1) vw::fuzz::put_record(again, p);
  for (auto const& p : ip2) vw::fuzz::put_record(again, p);
  vw::fuzz::check(again.size() == size && std::memcmp(again.data(), data, size) == 0);
  return 0;
}
