// The row kernels of the scale space (DoGScaleSpace, FastDoGDetector): its gradient planes and
// the search for DoG extrema, compiled once per instruction set of
// <vw/Image/kernels/HwyTargets.h> and dispatched at run time.
#ifndef VW_INTERESTPOINT_DETAIL_GRADIENTROWS_H
#define VW_INTERESTPOINT_DETAIL_GRADIENTROWS_H

#include <vw/FundamentalTypes.h>

#include <cstddef>

namespace vw::ip::detail {

/// For i < len, with gx = mid[i + 1] - mid[i - 1] and gy = below[i] - above[i] (y down):
/// mag[i] = sqrt(gx^2 + gy^2) and ang[i] = atan2(gy, gx) in [0, 2 pi), to 2e-4 rad (0.01 deg)
/// (0 where both are 0). mid[-1] and mid[len] must be readable.
void gradient_row(float const* above, float const* mid, float const* below, float* mag, float* ang,
                  std::ptrdiff_t len);

/// The i < len where c = rows[4][i] is an extremum of its 3 x 3 x 3 neighbourhood: rows[3 k + j]
/// is row j - 1 (relative) of DoG plane k - 1, each read at i - 1, i, i + 1; c > threshold
/// and c >= all 26 neighbours, or c < -threshold and c <= all of them. Written to out in
/// increasing order (at most len); returns how many.
int32 extrema_row(float const* const* rows, float threshold, int32 len, int32* out);

} // namespace vw::ip::detail

#endif // VW_INTERESTPOINT_DETAIL_GRADIENTROWS_H
