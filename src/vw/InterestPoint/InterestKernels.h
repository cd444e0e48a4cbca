// The per-pixel loops of the interest measures and of ImageInterestData, compiled once in the
// library (InterestKernels.cc) for float and double, so that every program gets the same
// values whatever its own compiler flags (no contraction into fused multiply-adds there).
// Internals (namespace detail), installed because the public templates use them.
#ifndef VW_INTERESTPOINT_INTERESTKERNELS_H
#define VW_INTERESTPOINT_INTERESTKERNELS_H

#include <cstddef>

namespace vw::ip::detail {

/// mag = sqrt(gx^2 + gy^2), ori = fast_atan2(gy, gx) over n values.
void gradient_polar(float const* gx, float const* gy, float* mag, float* ori, std::ptrdiff_t n);
void gradient_polar(double const* gx, double const* gy, double* mag, double* ori, std::ptrdiff_t n);

/// xx = s2 gx^2, xy = s2 gx gy, yy = s2 gy^2: the structure tensor's entries, scaled by s2.
void tensor_entries(float const* gx, float const* gy, float s2, float* xx, float* xy, float* yy, std::ptrdiff_t n);
void tensor_entries(double const* gx, double const* gy, double s2, double* xx, double* xy, double* yy,
                    std::ptrdiff_t n);

/// out = det / (trace + 1e-6) when k < 0, det - k trace^2 otherwise, of the smoothed tensor.
void harris_measure(float const* xx, float const* xy, float const* yy, float k, float* out, std::ptrdiff_t n);
void harris_measure(double const* xx, double const* xy, double const* yy, double k, double* out, std::ptrdiff_t n);

/// dxx = s2 (dxx + dyy), in place.
void scaled_laplacian(float* dxx, float const* dyy, float s2, std::ptrdiff_t n);
void scaled_laplacian(double* dxx, double const* dyy, double s2, std::ptrdiff_t n);

} // namespace vw::ip::detail

#endif // VW_INTERESTPOINT_INTERESTKERNELS_H
