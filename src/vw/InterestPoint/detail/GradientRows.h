// The row kernel of the scale space's gradient planes (DoGScaleSpace): compiled once per
// instruction set of <vw/Image/kernels/HwyTargets.h> and dispatched at run time.
#ifndef VW_INTERESTPOINT_DETAIL_GRADIENTROWS_H
#define VW_INTERESTPOINT_DETAIL_GRADIENTROWS_H

#include <cstddef>

namespace vw::ip::detail {

/// For i < len, with gx = mid[i + 1] - mid[i - 1] and gy = below[i] - above[i] (y down):
/// mag[i] = sqrt(gx^2 + gy^2) and ang[i] = atan2(gy, gx) in [0, 2 pi), to about 1e-5 rad
/// (0 where both are 0). mid[-1] and mid[len] must be readable.
void gradient_row(float const* above, float const* mid, float const* below, float* mag, float* ang,
                  std::ptrdiff_t len);

} // namespace vw::ip::detail

#endif // VW_INTERESTPOINT_DETAIL_GRADIENTROWS_H
