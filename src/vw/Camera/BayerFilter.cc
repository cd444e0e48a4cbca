// The demosaicing kernels of BayerFilter.h, instantiated for every standard channel type.
#include <vw/Camera/BayerFilter.h>

#include <cmath>

namespace vw {
namespace camera {
namespace detail {

namespace {

/// A sum in sixteenths as the channel type: rounded to nearest (halves up) and saturated for
/// integers, scaled for floating types.
template <class T, class A> inline T bayer_finish(A v) {
  if constexpr (std::is_floating_point_v<T>) {
    return T(v * A(0.0625));
  } else if constexpr (std::is_floating_point_v<A>) {  // 64-bit channels sum in double
    double const r = std::floor(v * 0.0625 + 0.5);
    if (r <= double(std::numeric_limits<T>::min())) return std::numeric_limits<T>::min();
    if (r >= double(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
    return T(r);
  } else {
    A const r = A((v + A(8)) >> 4);
    return T(std::clamp<A>(r, A(std::numeric_limits<T>::min()), A(std::numeric_limits<T>::max())));
  }
}

/// The rows around one output row, for the output columns of one parity: S[k] is the
/// column x = xp + 2k itself (S[k -+ 1]: x -+ 2), T[k] and T[k + 1] are x - 1 and x + 1. The
/// index is m for rows -2 .. 2 (m2 .. p2).
template <class A> struct BayerTaps {
  A const *S0, *T0, *Sm1, *Tm1, *Sp1, *Tp1, *Sm2, *Sp2;
};

// The two kernels of a row's pixels of one parity. All pointers are restrict-qualified
// parameters: T may be a character type, which could alias anything, and the loops only
// vectorize once the compiler knows the outputs do not overlap the inputs.
#define VW_BAYER_TAPS                                                                                     \
  A const* __restrict S0, A const* __restrict T0, A const* __restrict Sm1, A const* __restrict Tm1,       \
      A const* __restrict Sp1, A const* __restrict Tp1, A const* __restrict Sm2, A const* __restrict Sp2

/// A green pixel: G is the sample, the colours beside and above from the chroma kernels.
template <class T, class A>
void bayer_green_pixels(VW_BAYER_TAPS, T* __restrict g, T* __restrict hc, T* __restrict vc, std::ptrdiff_t n) {
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    A const c = S0[k];
    A const d = A(Tm1[k] + Tm1[k + 1] + Tp1[k] + Tp1[k + 1]);
    A const h2 = A(S0[k - 1] + S0[k + 1]);
    A const v2 = A(Sm2[k] + Sp2[k]);
    A const base = A(10 * c - 2 * d);
    g[k] = T(c);
    hc[k] = bayer_finish<T>(A(base + 8 * (T0[k] + T0[k + 1]) - 2 * h2 + v2));
    vc[k] = bayer_finish<T>(A(base + 8 * (Sm1[k] + Sp1[k]) - 2 * v2 + h2));
  }
}

/// A red or blue pixel: its own sample, green from the cross kernel, the other colour from
/// the diagonal one.
template <class T, class A>
void bayer_chroma_pixels(VW_BAYER_TAPS, T* __restrict own, T* __restrict g, T* __restrict other, std::ptrdiff_t n) {
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    A const c = S0[k];
    A const a1 = A(T0[k] + T0[k + 1] + Sm1[k] + Sp1[k]);
    A const d = A(Tm1[k] + Tm1[k + 1] + Tp1[k] + Tp1[k + 1]);
    A const s2 = A(S0[k - 1] + S0[k + 1] + Sm2[k] + Sp2[k]);
    own[k] = T(c);
    g[k] = bayer_finish<T>(A(8 * c + 4 * a1 - 2 * s2));
    other[k] = bayer_finish<T>(A(12 * c + 4 * d - 3 * s2));
  }
}
#undef VW_BAYER_TAPS

/// Channel arrays of one parity's columns, for one output row.
template <class T, class A>
void bayer_parity_row(BayerTaps<A> const& t, int here, int beside, int above, std::ptrdiff_t n, T* const* ch) {
  if (here == 1)
    bayer_green_pixels<T, A>(t.S0, t.T0, t.Sm1, t.Tm1, t.Sp1, t.Tp1, t.Sm2, t.Sp2, ch[1], ch[beside], ch[above], n);
  else
    bayer_chroma_pixels<T, A>(t.S0, t.T0, t.Sm1, t.Tm1, t.Sp1, t.Tp1, t.Sm2, t.Sp2, ch[here], ch[1], ch[2 - here],
                              n);
}

/// out[2k], out[2k + 1] = (r0, g0, b0)[k], (r1, g1, b1)[k]; a last single pixel when w is odd.
template <class T>
void bayer_interleave(T const* __restrict r0, T const* __restrict g0, T const* __restrict b0, T const* __restrict r1,
                      T const* __restrict g1, T const* __restrict b1, int32 w, PixelRGB<T>* out) {
  T* __restrict o = reinterpret_cast<T*>(out);
  std::ptrdiff_t const pairs = std::ptrdiff_t(w) / 2;
  for (std::ptrdiff_t k = 0; k < pairs; ++k) {
    o[6 * k] = r0[k], o[6 * k + 1] = g0[k], o[6 * k + 2] = b0[k];
    o[6 * k + 3] = r1[k], o[6 * k + 4] = g1[k], o[6 * k + 5] = b1[k];
  }
  if (w % 2) o[6 * pairs] = r0[pairs], o[6 * pairs + 1] = g0[pairs], o[6 * pairs + 2] = b0[pairs];
}

} // namespace

template <class T>
void bayer_demosaic_tile(BayerAcc_t<T> const* src, std::ptrdiff_t L, int32 ex0, int32 w, int32 h, int32 x0,
                         int32 y0, BayerPattern pattern, PixelRGB<T>* out, std::ptrdiff_t ostride) {
  using A = BayerAcc_t<T>;
  // Per parity, the three channels of its columns of the current row (planar: the kernel
  // loops vectorize), then interleaved into the output row.
  std::ptrdiff_t const half = std::ptrdiff_t(w) / 2 + 1;
  static thread_local std::vector<T> scratch;
  scratch.resize(std::size_t(6 * half));
  T* ch[2][3];
  for (int p = 0; p < 2; ++p)
    for (int c = 0; c < 3; ++c) ch[p][c] = scratch.data() + (3 * p + c) * half;
  int32 const x1 = x0 + w;
  for (int32 j = 0; j < h; ++j) {
    int32 const y = y0 + j;
    auto row = [&](int dy, int par) { return src + (2 * std::ptrdiff_t(j + 2 + dy) + par) * L; };
    std::ptrdiff_t n[2];
    for (int p = 0; p < 2; ++p) {
      int32 const xp = (x0 & 1) == p ? x0 : x0 + 1;  // first column of parity p
      n[p] = xp < x1 ? (x1 - xp + 1) / 2 : 0;
      if (n[p] == 0) continue;
      std::ptrdiff_t const ms = (xp - p - ex0) / 2;  // index of xp in its parity's array
      int const q = 1 - p;                            // the other parity
      std::ptrdiff_t const mt = p == 0 ? ms - 1 : ms;  // index of xp - 1 in the other's array
      BayerTaps<A> const t{row(0, p) + ms,  row(0, q) + mt, row(-1, p) + ms, row(-1, q) + mt,
                           row(1, p) + ms,  row(1, q) + mt, row(-2, p) + ms, row(2, p) + ms};
      bayer_parity_row<T, A>(t, bayer_color(pattern, p, y), bayer_color(pattern, p + 1, y),
                             bayer_color(pattern, p, y + 1), n[p], ch[p]);
    }
    PixelRGB<T>* o = out + std::ptrdiff_t(j) * ostride;
    // Parity of x0 first, then the other, alternating.
    int const first = x0 & 1, second = 1 - first;
    bayer_interleave<T>(ch[first][0], ch[first][1], ch[first][2], ch[second][0], ch[second][1], ch[second][2], w, o);
  }
}

#define VW_BAYER_INSTANTIATE(T)                                                                       \
  template void bayer_demosaic_tile<T>(BayerAcc_t<T> const*, std::ptrdiff_t, int32, int32, int32, int32, int32, \
                                       BayerPattern, PixelRGB<T>*, std::ptrdiff_t);
VW_BAYER_INSTANTIATE(int8_t)
VW_BAYER_INSTANTIATE(uint8_t)
VW_BAYER_INSTANTIATE(int16_t)
VW_BAYER_INSTANTIATE(uint16_t)
VW_BAYER_INSTANTIATE(int32_t)
VW_BAYER_INSTANTIATE(uint32_t)
VW_BAYER_INSTANTIATE(int64_t)
VW_BAYER_INSTANTIATE(uint64_t)
VW_BAYER_INSTANTIATE(float)
VW_BAYER_INSTANTIATE(double)
#undef VW_BAYER_INSTANTIATE

} // namespace detail
} // namespace camera
} // namespace vw
