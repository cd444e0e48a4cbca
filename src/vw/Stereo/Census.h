// Census and ternary census transforms: the costs of the semi-global matchers and of the
// CENSUS_CORRELATOR / TERNARY_CENSUS_CORRELATOR block matchers (beyond the guide).
//
//   ImageView<uint64> lc = census_transform(left, Vector2i(9, 7));
//   int cost = census_distance(lc(x, y), rc(x + d, y));      // Hamming distance
//
// A census code holds one bit per neighbour of a window centred on the pixel (the centre
// excluded), row by row: bit set where the neighbour is darker than the centre. The ternary
// census holds two bits per neighbour: 01 brighter by more than epsilon, 10 darker by more
// than epsilon, 00 within epsilon, so that the Hamming distance counts 1 for a
// similar/different pair and 2 for darker/brighter. Outside the image the nearest edge pixel
// is read (constant edge extension), so every pixel has a full code.
#ifndef VW_STEREO_CENSUS_H
#define VW_STEREO_CENSUS_H

#include <vw/FundamentalTypes.h>
#include <vw/Image/ImageView.h>
#include <vw/Math/Vector.h>

#include <bit>

namespace vw::stereo {

/// Census codes of a window of window.x × window.y pixels (both odd, at most 64 neighbours:
/// 9×7 is the largest common choice). ArgumentErr on an even, empty or too large window.
ImageView<uint64> census_transform(ImageView<float> const& image, Vector2i window);

/// Ternary census codes (two bits per neighbour, at most 32 neighbours: 5×5 or 7×3).
/// epsilon ≥ 0 is the band around the centre's value counted as "similar".
ImageView<uint64> ternary_census_transform(ImageView<float> const& image, Vector2i window, float epsilon);

/// The Hamming distance of two codes: the matching cost of census and ternary census.
inline int32 census_distance(uint64 a, uint64 b) { return std::popcount(a ^ b); }

}  // namespace vw::stereo

#endif  // VW_STEREO_CENSUS_H
