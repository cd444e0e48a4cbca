// The point file parsers working on bytes in memory: the readers of <vw/InterestPoint/
// InterestData.h> load the file and call these, and the fuzz targets call them directly.
// `name` is the file name the messages give.
#ifndef VW_INTERESTPOINT_DETAIL_POINTFILES_H
#define VW_INTERESTPOINT_DETAIL_POINTFILES_H

#include <vw/InterestPoint/InterestData.h>

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace vw::ip::detail {

std::vector<InterestPoint> parse_binary_ip_file(unsigned char const* data, std::size_t size,
                                                std::string const& name);
void parse_binary_match_file(unsigned char const* data, std::size_t size, std::string const& name,
                             std::vector<InterestPoint>& ip1, std::vector<InterestPoint>& ip2);
std::vector<InterestPoint> parse_lowe_ascii_ip_file(std::string_view text, std::string const& name);

/// The longest descriptor a reader accepts (a PatchDescriptor has 1681 values): a longer
/// one is taken as a corrupt length.
inline constexpr std::size_t max_descriptor_length = 1u << 16;

} // namespace vw::ip::detail

#endif // VW_INTERESTPOINT_DETAIL_POINTFILES_H
