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

} // namespace

template <class T>
void bayer_demosaic_tile(BayerAcc_t<T> const* src, std::ptrdiff_t sstride, int32 w, int32 h, int32 x0, int32 y0,
                         BayerPattern pattern, PixelRGB<T>* out, std::ptrdiff_t ostride) {
  using A = BayerAcc_t<T>;
  // Per output row, the five candidate values of every pixel in sixteenths, each over the
  // whole row in unit stride (so the loops vectorize; each pixel then picks three of them).
  static thread_local std::vector<A> scratch;
  scratch.resize(std::size_t(w) * 5);
  A* const C = scratch.data();  // the sampled value itself
  A* const G = C + w;           // green at a red or blue pixel
  A* const Hc = G + w;          // the colour of the horizontal neighbours at a green pixel
  A* const Vc = Hc + w;         // the colour of the vertical neighbours at a green pixel
  A* const D = Vc + w;          // the colour of the diagonal neighbours at a red or blue pixel
  for (int32 j = 0; j < h; ++j) {
    A const* __restrict r0 = src + std::ptrdiff_t(j + 2) * sstride + 2;
    A const* __restrict rm1 = r0 - sstride;
    A const* __restrict rp1 = r0 + sstride;
    A const* __restrict rm2 = r0 - 2 * sstride;
    A const* __restrict rp2 = r0 + 2 * sstride;
    for (int32 i = 0; i < w; ++i) {
      A const c = r0[i];
      A const h1 = A(r0[i - 1] + r0[i + 1]);
      A const v1 = A(rm1[i] + rp1[i]);
      A const d = A(rm1[i - 1] + rm1[i + 1] + rp1[i - 1] + rp1[i + 1]);
      A const h2 = A(r0[i - 2] + r0[i + 2]);
      A const v2 = A(rm2[i] + rp2[i]);
      C[i] = A(16 * c);
      G[i] = A(8 * c + 4 * (h1 + v1) - 2 * (h2 + v2));
      Hc[i] = A(10 * c + 8 * h1 - 2 * d - 2 * h2 + v2);
      Vc[i] = A(10 * c + 8 * v1 - 2 * d - 2 * v2 + h2);
      D[i] = A(12 * c + 4 * d - 3 * (h2 + v2));
    }
    // Which candidate gives red, green and blue at even and odd columns of this row.
    int32 const y = y0 + j;
    A const* sel[2][3];
    for (int par = 0; par < 2; ++par) {
      int const here = bayer_color(pattern, par, y);
      int const beside = bayer_color(pattern, par + 1, y);  // the horizontal neighbours' colour
      int const above = bayer_color(pattern, par, y + 1);   // the vertical neighbours' colour
      if (here == 1) {
        sel[par][1] = C;
        sel[par][beside] = Hc;
        sel[par][above] = Vc;
      } else {
        sel[par][here] = C;
        sel[par][1] = G;
        sel[par][2 - here] = D;
      }
    }
    PixelRGB<T>* o = out + std::ptrdiff_t(j) * ostride;
    auto put = [&](int32 i, A const* const* s) {
      o[i] = PixelRGB<T>(bayer_finish<T>(s[0][i]), bayer_finish<T>(s[1][i]), bayer_finish<T>(s[2][i]));
    };
    int32 i = 0;
    if ((x0 & 1) != 0 && w > 0) put(i++, sel[1]);  // from here on, i even is column parity 0
    A const* const* e = sel[0];
    A const* const* od = sel[1];
    for (; i + 1 < w; i += 2) {
      put(i, e);
      put(i + 1, od);
    }
    if (i < w) put(i, e);
  }
}

#define VW_BAYER_INSTANTIATE(T)                                                                       \
  template void bayer_demosaic_tile<T>(BayerAcc_t<T> const*, std::ptrdiff_t, int32, int32, int32, int32, \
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
