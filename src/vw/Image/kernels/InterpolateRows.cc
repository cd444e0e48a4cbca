// The transforms' interpolation row kernels of <vw/Image/RowKernels.h>, compiled once per
// instruction set of HwyTargets.h and dispatched at run time. These are scalar loops the
// compiler vectorizes for each target (the weights and offsets of a chunk of positions; the
// taps are gathers): Highway supplies the per-target compilation and the dispatch. The
// arithmetic is TransformView's edge path (combine, cubic_sum) operation for operation, so a
// pixel is the same whichever path computes it.
#include <vw/Image/kernels/HwyTargets.h>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vw/Image/kernels/InterpolateRows.cc"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <vw/Image/Interpolation.h>
#include <vw/Image/RowKernels.h>

#include <algorithm>
#include <cstddef>

HWY_BEFORE_NAMESPACE();
namespace vw::detail::HWY_NAMESPACE {

// The window's fields are copied into locals and the flags gathered in a local array: stores
// through unsigned char (the flags, uint8 pixels) may alias anything, and would make the
// compiler reload every field and position after each one, and not vectorize.

/// Bilinear samples; NC channels a pixel (0: win.nch), unit column stride when kUnit.
template <class T, int NC, bool kUnit>
HWY_INLINE void bilinear_loop(SampleWindow<T> const& win, double const* sx, double const* sy, int32 n, T* out,
                              unsigned char* inside) {
  using F = InterpolationFloat_t<T>;
  constexpr int32 kChunk = 256;
  int32 const nc = NC ? NC : win.nch, x0 = win.x0, y0 = win.y0;
  std::ptrdiff_t const cs = kUnit ? nc : win.cs, rs = win.rs;
  T const* const base = win.base;
  double const xlo = x0, xhi = x0 + win.w - 1.0, ylo = y0, yhi = y0 + win.h - 1.0;
  unsigned char flags[kChunk];
  for (int32 i0 = 0; i0 < n; i0 += kChunk) {
    int32 const m = std::min(kChunk, n - i0);
    for (int32 k = 0; k < m; ++k) {
      double const x = sx[i0 + k], y = sy[i0 + k];
      bool const in = x >= xlo && x < xhi && y >= ylo && y < yhi;
      flags[k] = in;
      if (!in) continue;
      int32 const ix = int32(x), iy = int32(y);  // x0, y0 >= 0: truncation is floor
      T const* const c = base + (ix - x0) * cs + (iy - y0) * rs;
      F const tx = F(x - double(ix)), ty = F(y - double(iy));
      T* const o = out + std::ptrdiff_t(i0 + k) * nc;
      for (int32 ch = 0; ch < nc; ++ch) {
        F const top = F(c[ch]) * (1 - tx) + F(c[cs + ch]) * tx;
        F const bot = F(c[rs + ch]) * (1 - tx) + F(c[rs + cs + ch]) * tx;
        o[ch] = round_channel<T>(F(top * (1 - ty) + bot * ty));
      }
    }
    std::copy_n(flags, m, inside + i0);
  }
}

/// Bicubic samples in chunks: the weights and offsets of a chunk first (pure arithmetic,
/// which vectorizes), then the 16-tap sums.
template <class T, int NC, bool kUnit>
HWY_INLINE void bicubic_loop(SampleWindow<T> const& win, double const* sx, double const* sy, int32 n, T* out,
                             unsigned char* inside) {
  using F = InterpolationFloat_t<T>;
  constexpr int32 kChunk = 128;
  int32 const nc = NC ? NC : win.nch, x0 = win.x0, y0 = win.y0;
  std::ptrdiff_t const cs = kUnit ? nc : win.cs, rs = win.rs;
  T const* const base = win.base;
  double const xlo = x0 + 1.0, xhi = x0 + win.w - 2.0, ylo = y0 + 1.0, yhi = y0 + win.h - 2.0;
  alignas(64) F wx[4 * kChunk], wy[4 * kChunk];
  alignas(64) std::ptrdiff_t off[kChunk];
  alignas(64) unsigned char flags[kChunk];
  for (int32 i0 = 0; i0 < n; i0 += kChunk) {
    int32 const m = std::min(kChunk, n - i0);
    for (int32 k = 0; k < m; ++k) {
      double const x = sx[i0 + k], y = sy[i0 + k];
      bool const in = x >= xlo && x < xhi && y >= ylo && y < yhi;
      double const xs = in ? x : xlo, ys = in ? y : ylo;  // keeps the conversions defined
      int32 const ix = int32(xs), iy = int32(ys);
      F w[4];
      BicubicInterpolation::weights(F(xs - double(ix)), w);
      for (int32 t = 0; t < 4; ++t) wx[t * kChunk + k] = w[t];
      BicubicInterpolation::weights(F(ys - double(iy)), w);
      for (int32 t = 0; t < 4; ++t) wy[t * kChunk + k] = w[t];
      off[k] = (ix - x0) * cs + (iy - y0) * rs;
      flags[k] = in;
    }
    for (int32 k = 0; k < m; ++k) {
      if (!flags[k]) continue;
      T const* const c = base + off[k];
      T* const o = out + std::ptrdiff_t(i0 + k) * nc;
      for (int32 ch = 0; ch < nc; ++ch) {
        F sum = F(0);
        for (int32 j = 0; j < 4; ++j) {
          F line = F(0);
          for (int32 t = 0; t < 4; ++t) line = F(line + F(c[(t - 1) * cs + (j - 1) * rs + ch]) * wx[t * kChunk + k]);
          sum = F(sum + line * wy[j * kChunk + k]);
        }
        o[ch] = round_channel<T>(sum);
      }
    }
    std::copy_n(flags, m, inside + i0);
  }
}

// One gray, unit-stride loop (the common case, where the compiler knows every stride) and
// one for any channel count and stride.
template <class T>
HWY_INLINE void bilinear_t(SampleWindow<T> const& win, double const* sx, double const* sy, int32 n, T* out,
                           unsigned char* inside) {
  if (win.nch == 1 && win.cs == 1) bilinear_loop<T, 1, true>(win, sx, sy, n, out, inside);
  else bilinear_loop<T, 0, false>(win, sx, sy, n, out, inside);
}
template <class T>
HWY_INLINE void bicubic_t(SampleWindow<T> const& win, double const* sx, double const* sy, int32 n, T* out,
                          unsigned char* inside) {
  if (win.nch == 1 && win.cs == 1) bicubic_loop<T, 1, true>(win, sx, sy, n, out, inside);
  else bicubic_loop<T, 0, false>(win, sx, sy, n, out, inside);
}

#define VW_INTERP_ENTRY(T, NAME)                                                                          \
  void Bilinear##NAME(SampleWindow<T> const& win, double const* sx, double const* sy, int32 n, T* out,    \
                      unsigned char* inside) {                                                            \
    bilinear_t(win, sx, sy, n, out, inside);                                                              \
  }                                                                                                       \
  void Bicubic##NAME(SampleWindow<T> const& win, double const* sx, double const* sy, int32 n, T* out,     \
                     unsigned char* inside) {                                                             \
    bicubic_t(win, sx, sy, n, out, inside);                                                               \
  }
VW_INTERP_ENTRY(uint8, U8)
VW_INTERP_ENTRY(uint16, U16)
VW_INTERP_ENTRY(int16, I16)
VW_INTERP_ENTRY(float, F32)
VW_INTERP_ENTRY(double, F64)
#undef VW_INTERP_ENTRY

} // namespace vw::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vw::detail {

#define VW_INTERP_EXPORT(T, NAME)                                                                           \
  HWY_EXPORT(Bilinear##NAME);                                                                               \
  HWY_EXPORT(Bicubic##NAME);                                                                                \
  void bilinear_row(SampleWindow<T> const& win, double const* sx, double const* sy, int32 n, T* out,        \
                    unsigned char* inside) {                                                                \
    HWY_DYNAMIC_DISPATCH(Bilinear##NAME)(win, sx, sy, n, out, inside);                                      \
  }                                                                                                         \
  void bicubic_row(SampleWindow<T> const& win, double const* sx, double const* sy, int32 n, T* out,         \
                   unsigned char* inside) {                                                                 \
    HWY_DYNAMIC_DISPATCH(Bicubic##NAME)(win, sx, sy, n, out, inside);                                       \
  }
VW_INTERP_EXPORT(uint8, U8)
VW_INTERP_EXPORT(uint16, U16)
VW_INTERP_EXPORT(int16, I16)
VW_INTERP_EXPORT(float, F32)
VW_INTERP_EXPORT(double, F64)
#undef VW_INTERP_EXPORT

} // namespace vw::detail
#endif // HWY_ONCE
