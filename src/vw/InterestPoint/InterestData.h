// The interest point record every part of the module passes around (guide chapter 11).
#ifndef VW_INTERESTPOINT_INTERESTDATA_H
#define VW_INTERESTPOINT_INTERESTDATA_H

#include <vw/FundamentalTypes.h>
#include <vw/Math/Vector.h>

#include <cstddef>
#include <iosfwd>
#include <list>
#include <string>
#include <vector>

namespace vw::ip {

/// One detected feature: where it is (sub-pixel), at which scale and orientation, how
/// strong, and the descriptor that identifies it across images.
struct InterestPoint {
  using descriptor_type = Vector<float>;
  using iterator = descriptor_type::iterator;
  using const_iterator = descriptor_type::const_iterator;

  InterestPoint(float x = 0, float y = 0, float scale = 1, float interest = 0, float ori = 0,
                bool pol = false, uint32 octave = 0, uint32 scale_lvl = 0)
    : x(x), y(y), scale(scale), ix(pixel_of(x)), iy(pixel_of(y)), orientation(ori),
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

  /// The integer pixel of a coordinate: truncated toward zero, clamped to int32, NaN -> 0
  /// (a plain int32(v) is undefined for those, and files can hold anything).
  static int32 pixel_of(float v) {
    if (!(v == v)) return 0;
    if (v >= 2147483648.0f) return 2147483647;
    if (v < -2147483648.0f) return -2147483647 - 1;
    return int32(v);
  }

  /// Sorting puts the most interesting points first (descending interest).
  bool operator<(InterestPoint const& other) const { return other.interest < interest; }
};

using InterestPointList = std::list<InterestPoint>;

/// "(x, y) scale s orientation o interest i", for messages and test failures.
std::ostream& operator<<(std::ostream& os, InterestPoint const& point);

// ---- Point files (module notes 5; the layouts are in docs/interest-points.md) ----------
// Binary files are little-endian with 64-bit counts, as the Ames Stereo Pipeline writes
// them. One point record is 45 + 4n bytes: f32 x, f32 y, i32 ix, i32 iy, f32 orientation,
// f32 scale, f32 interest, u8 polarity, u32 octave, u32 scale_lvl, u64 n, n x f32
// descriptor. Writers are atomic (a failed write leaves no file) and throw IOErr naming the
// file; readers throw IOErr naming the file and what is wrong with it, and never allocate
// for more points than the file can hold.

/// `.vwip`: u64 N, then N records.
void write_binary_ip_file(std::string const& file, std::vector<InterestPoint> const& points);
void write_binary_ip_file(std::string const& file, InterestPointList const& points);
std::vector<InterestPoint> read_binary_ip_file(std::string const& file);

/// `.match`: u64 N1, u64 N2 (equal), N1 records of image 1, then N2 of image 2; pair k is
/// (ip1[k], ip2[k]). ArgumentErr when the two lists differ in length.
void write_binary_match_file(std::string const& file, std::vector<InterestPoint> const& ip1,
                             std::vector<InterestPoint> const& ip2);
void write_binary_match_file(std::string const& file, InterestPointList const& ip1,
                             InterestPointList const& ip2);
void read_binary_match_file(std::string const& file, std::vector<InterestPoint>& ip1,
                            std::vector<InterestPoint>& ip2);

/// Lowe's ASCII `.key`: "N D", then per point "y x scale orientation" (%.2f %.2f %.2f %.3f,
/// orientation wrapped to [-pi, pi]) and the descriptor as floor(v * 255) clamped to 0..255,
/// 20 values a line. IOErr for an empty list; ArgumentErr when descriptor lengths differ.
void write_lowe_ascii_ip_file(std::string const& file, std::vector<InterestPoint> const& points);
void write_lowe_ascii_ip_file(std::string const& file, InterestPointList const& points);
/// Reads a `.key` back: positions, scale and orientation as printed, each descriptor value k
/// as (k + 0.5) / 255, the middle of the bin it was written from (so writing the points again
/// gives the same file). interest 0, polarity false, octave and scale_lvl 0.
std::vector<InterestPoint> read_lowe_ascii_ip_file(std::string const& file);

/// The points' positions as homogeneous vectors (x, y, 1), for RANSAC and the fitters.
std::vector<Vector3> iplist_to_vectorlist(std::vector<InterestPoint> const& points);
std::vector<Vector3> iplist_to_vectorlist(InterestPointList const& points);
/// Points at (x / w, y / w) (w = 0 is taken as 1: a Vector3 made by hand may leave it 0),
/// scale 1 and no descriptor.
std::vector<InterestPoint> vectorlist_to_iplist(std::vector<Vector3> const& points);

} // namespace vw::ip

#endif // VW_INTERESTPOINT_INTERESTDATA_H
