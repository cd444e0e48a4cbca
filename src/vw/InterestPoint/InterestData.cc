#include <vw/InterestPoint/InterestData.h>

#include <ostream>

namespace vw::ip {

std::ostream& operator<<(std::ostream& os, InterestPoint const& point) {
  return os << '(' << point.x << ", " << point.y << ") scale " << point.scale << " orientation "
            << point.orientation << " interest " << point.interest;
}

} // namespace vw::ip
