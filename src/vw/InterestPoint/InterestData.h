// The interest point record every part of the module passes around (guide chapter 11).
#ifndef VW_INTERESTPOINT_INTERESTDATA_H
#define VW_INTERESTPOINT_INTERESTDATA_H

#include <vw/FundamentalTypes.h>
#include <vw/Math/Vector.h>

#include <cstddef>
#include <iosfwd>
#include <list>

namespace vw::ip {

/// One detected feature: where it is (sub-pixel), at which scale and orientation, how
/// strong, and the descriptor that identifies it across images.
struct InterestPoint {
  using descriptor_type = Vector<float>;
  using iterator = descriptor_type::iterator;
  using const_iterator = descriptor_type::const_iterator;

  InterestPoint(float x = 0, float y = 0, float scale = 1, float interest = 0, float ori = 0,
                bool pol = false, uint32 octave = 0, uint32 scale_lvl = 0)
    : x(x), y(y), scale(scale), ix(int32(x)), iy(int32(y)), orientation(ori),
      interest(interest), polarity(pol), octave(octave), scale_lvl(scale_lvl) {}

  float x, y;            ///< sub-pixel position: column, row
  float scale;           ///< the detection scale (sigma, in pixels of the source image)
  int32 ix, iy;          ///< the integer pixel it was detected at
  float orientation;     ///< the dominant gradient direction, radians
  float interest;        ///< the interest measure's value
  bool polarity;         ///< the sign of the interest (a bright or a dark blob)
  uint32 octave;         ///< the octave and the scale level within it
  uint32 scale_lvl;
  descriptor_type descriptor;

  /// The descriptor's length and values.
  std::size_t size() const { return descriptor.size(); }
  iterator begin() { return descriptor.begin(); }
  iterator end() { return descriptor.end(); }
  const_iterator begin() const { return descriptor.begin(); }
  const_iterator end() const { return descriptor.end(); }

  /// Sorting puts the most interesting points first (descending interest).
  bool operator<(InterestPoint const& other) const { return other.interest < interest; }
};

using InterestPointList = std::list<InterestPoint>;

/// "(x, y) scale s orientation o interest i", for messages and test failures.
std::ostream& operator<<(std::ostream& os, InterestPoint const& point);

} // namespace vw::ip

#endif // VW_INTERESTPOINT_INTERESTDATA_H
