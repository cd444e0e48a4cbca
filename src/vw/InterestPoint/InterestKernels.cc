// The per-pixel loops of InterestKernels.h. The square root never sees a negative
// argument and nothing reads floating-point exceptions: this file is compiled with
// -fno-math-errno -fno-trapping-math (CMakeLists.txt) so that the loops vectorize.

#include <vw/InterestPoint/ImageInterestData.h>
#include <vw/InterestPoint/InterestKernels.h>

#include <cmath>

namespace vw::ip::detail {

namespace {
template <class T> void polar(T const* gx, T const* gy, T* mag, T* ori, std::ptrdiff_t n) {
  for (std::ptrdiff_t i = 0; i < n; ++i) mag[i] = std::sqrt(gx[i] * gx[i] + gy[i] * gy[i]);
  for (std::ptrdiff_t i = 0; i < n; ++i) ori[i] = fast_atan2(gy[i], gx[i]);
}
template <class T> void tensor(T const* gx, T const* gy, T s2, T* xx, T* xy, T* yy, std::ptrdiff_t n) {
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    T const a = gx[i], b = gy[i];
    xx[i] = s2 * a * a;
    xy[i] = s2 * a * b;
    yy[i] = s2 * b * b;
  }
}
template <class T> void harris(T const* xx, T const* xy, T const* yy, T k, T* out, std::ptrdiff_t n) {
  if (k < 0) {
    for (std::ptrdiff_t i = 0; i < n; ++i) out[i] = (xx[i] * yy[i] - xy[i] * xy[i]) / (xx[i] + yy[i] + T(1e-6));
  } else {
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      T const trace = xx[i] + yy[i];
      out[i] = (xx[i] * yy[i] - xy[i] * xy[i]) - k * trace * trace;
    }
  }
}
template <class T> void laplacian(T* dxx, T const* dyy, T s2, std::ptrdiff_t n) {
  for (std::ptrdiff_t i = 0; i < n; ++i) dxx[i] = s2 * (dxx[i] + dyy[i]);
}
} // namespace

void gradient_polar(float const* gx, float const* gy, float* mag, float* ori, std::ptrdiff_t n) { polar(gx, gy, mag, ori, n); }
void gradient_polar(double const* gx, double const* gy, double* mag, double* ori, std::ptrdiff_t n) {
  polar(gx, gy, mag, ori, n);
}
void tensor_entries(float const* gx, float const* gy, float s2, float* xx, float* xy, float* yy, std::ptrdiff_t n) {
  tensor(gx, gy, s2, xx, xy, yy, n);
}
void tensor_entries(double const* gx, double const* gy, double s2, double* xx, double* xy, double* yy,
                    std::ptrdiff_t n) {
  tensor(gx, gy, s2, xx, xy, yy, n);
}
void harris_measure(float const* xx, float const* xy, float const* yy, float k, float* out, std::ptrdiff_t n) {
  harris(xx, xy, yy, k, out, n);
}
void harris_measure(double const* xx, double const* xy, double const* yy, double k, double* out, std::ptrdiff_t n) {
  harris(xx, xy, yy, k, out, n);
}
void scaled_laplacian(float* dxx, float const* dyy, float s2, std::ptrdiff_t n) { laplacian(dxx, dyy, s2, n); }
void scaled_laplacian(double* dxx, double const* dyy, double s2, std::ptrdiff_t n) { laplacian(dxx, dyy, s2, n); }

} // namespace vw::ip::detail
