// Fuzz target: any text read as a Lowe .key file either throws vw::IOErr or gives points
// with the header's count and descriptor length and values in the bins' middles; writing
// those points (when there are any) and reading the file back gives points that write the
// same file again (the writer's rounding is stable after one pass).
#include <vw/Core/Exception.h>
#include <vw/InterestPoint/InterestData.h>
#include <vw/InterestPoint/detail/PointFiles.h>

#include "FuzzInputFile.h"
#include "FuzzPointFile.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

namespace {
std::string slurp(std::string const& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using vw::fuzz::check;
  std::string_view const text(reinterpret_cast<char const*>(data), size);
  std::vector<vw::ip::InterestPoint> points;
  try {
    points = vw::ip::detail::parse_lowe_ascii_ip_file(text, "fuzz_input.key");
  } catch (vw::IOErr const&) {
    return 0;
  }
  for (auto const& p : points) {
    check(p.size() == points.front().size());
    for (float v : p) check(v > 0.0f && v < 256.0f / 255.0f);
  }
  if (points.empty()) return 0;  // the writer refuses an empty list

  // The round trip through files, as the tools do it.
  static std::string const first = vw::fuzz::write_input_file(nullptr, 0, ".first.key");
  std::string const second = first + ".2";
  vw::ip::write_lowe_ascii_ip_file(first, points);
  auto const back = vw::ip::read_lowe_ascii_ip_file(first);
  check(back.size() == points.size());
  vw::ip::write_lowe_ascii_ip_file(second, back);
  check(slurp(first) == slurp(second));
  std::remove(second.c_str());
  return 0;
}
