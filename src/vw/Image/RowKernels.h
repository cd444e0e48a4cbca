// The row kernels of the library: the innermost loops of the filters and of the transforms'
// interpolation, compiled in the library (src/vw/Image/kernels/*.cc) once per instruction set
// and dispatched at run time to the widest one the CPU has (Google Highway). Headers call
// these instead of holding SIMD code, so nothing a user includes depends on the -m flags it
// is compiled with, and every build of a program gets the same pixels at the same speed.
// Each kernel gives the same result on every instruction set: only multiplications and
// additions, in a fixed order per output value (no fused multiply-add, no reassociation).
// See docs/how-it-works.md, "Where SIMD lives".
#ifndef VW_IMAGE_ROWKERNELS_H
#define VW_IMAGE_ROWKERNELS_H

#include <vw/FundamentalTypes.h>

#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

namespace vw::detail {

/// One weight pair of weighted_sum2: input row r at column offset dx feeds the first output
/// row with w0 and the second with w1.
template <class F> struct FilterPair {
  int32 r, dx;
  F w0, w1;
};

/// out[i] = sum_k w[k] src[k][i] for i < len, n >= 1 taps. sym = +1 when w[k] == w[n-1-k]
/// (the paired rows are added before the multiply), -1 when w[k] == -w[n-1-k] (subtracted),
/// 0 otherwise. Order per value: sym 0: w[0] src[0] + w[1] src[1] + ...; sym != 0: the
/// middle tap (zero for even n) + w[0] (src[0] +- src[n-1]) + w[1] (...) + ... .
void weighted_sum(float* out, float const* const* src, float const* w, int32 n, int sym, std::ptrdiff_t len);
void weighted_sum(double* out, double const* const* src, double const* w, int32 n, int sym, std::ptrdiff_t len);

/// Two output rows of a dense kw x kh kernel (kh >= 2) at once, for i < len: src[e] and
/// pairs[e], e < kw (kh + 1), r-major, are the input rows and weights; out0[i] sums
/// pairs[e].w0 src[e][i] for e < kw kh, out1[i] sums pairs[e].w1 src[e][i] for e >= kw, each
/// in increasing e.
void weighted_sum2(float* out0, float* out1, float const* const* src, FilterPair<float> const* pairs, int32 kw,
                   int32 kh, std::ptrdiff_t len);
void weighted_sum2(double* out0, double* out1, double const* const* src, FilterPair<double> const* pairs,
                   int32 kw, int32 kh, std::ptrdiff_t len);

/// An interleaved image region for the interpolation kernels: channel c of pixel (x, y) is
/// base[(x - x0) cs + (y - y0) rs + c] (strides in channels), nch channels a pixel, for x in
/// [x0, x0 + w), y in [y0, y0 + h); x0, y0 >= 0.
template <class T> struct SampleWindow {
  T const* base;
  std::ptrdiff_t cs, rs;
  int32 x0, y0, w, h, nch;
};

/// The channel types the interpolation kernels are compiled for (others stay in the header).
template <class T>
inline constexpr bool IsInterpolationKernelChannel_v =
    std::is_same_v<T, uint8> || std::is_same_v<T, uint16> || std::is_same_v<T, int16> ||
    std::is_same_v<T, float> || std::is_same_v<T, double>;

/// Bilinear (2x2 taps from floor(x)) or bicubic (4x4 from floor(x) - 1, Keys a = -0.75)
/// samples of win at (sx[i], sy[i]), i < n: where all the taps lie in win, inside[i] = 1 and
/// out[i nch + c] is the value interpolate_at gives (computed in float, double for double
/// channels, in its order, rounded and saturated to T); elsewhere inside[i] = 0 and out is
/// left alone, for the caller's edge extension.
#define VW_DECLARE_INTERPOLATION_KERNELS(T)                                                              \
  void bilinear_row(SampleWindow<T> const& win, double const* sx, double const* sy, int32 n, T* out,    \
                    unsigned char* inside);                                                             \
  void bicubic_row(SampleWindow<T> const& win, double const* sx, double const* sy, int32 n, T* out,     \
                   unsigned char* inside);
VW_DECLARE_INTERPOLATION_KERNELS(uint8)
VW_DECLARE_INTERPOLATION_KERNELS(uint16)
VW_DECLARE_INTERPOLATION_KERNELS(int16)
VW_DECLARE_INTERPOLATION_KERNELS(float)
VW_DECLARE_INTERPOLATION_KERNELS(double)
#undef VW_DECLARE_INTERPOLATION_KERNELS

/// The instruction set the row kernels run with ("AVX2", "SSE4", "EMU128": Highway's names).
std::string row_kernel_target();
/// The instruction sets they were compiled for that this CPU runs, best first.
std::vector<std::string> row_kernel_targets();
/// For tests and benchmarks (not thread-safe): run the kernels with the named one of
/// row_kernel_targets(); "" returns to the best. An unknown name is an ArgumentErr.
void set_row_kernel_target(std::string const& name);

} // namespace vw::detail

#endif // VW_IMAGE_ROWKERNELS_H
