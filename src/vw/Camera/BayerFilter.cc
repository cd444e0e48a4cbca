// The demosaicing kernels of BayerFilter.h, instantiated for every standard channel type.
//
// A row of the mosaic alternates one chroma colour (R or B) with G. The kernels work on pixel
// pairs that start at a chroma pixel: (chroma at x, green at x + 1), so the CFA phase is
// chosen once per row, never per pixel. For uint8 and uint16 the pairs inside the image are
// computed with Google Highway, compiled for every x86 (or Arm) SIMD level and dispatched at
// run time to the widest the CPU has (HWY_DYNAMIC_DISPATCH), so that neither the library's
// nor its consumer's -m flags decide. The trick that makes it cheap: loading the uint8 row at
// a chroma column as uint16 lanes puts a whole pair in each lane, the chroma sample in the
// low byte and the green one in the high byte (little-endian), so a mask and a shift split
// the columns by parity and an OR puts them back; the sums run in int16 (uint8 in, at most
// 28 * 255 + 8 in magnitude) or int32 (uint16 in). The few pixels within 2 of the left and
// right edges, and every pixel of the other channel types, take the scalar path, which
// computes the same integers (the results are identical; TestBayerFilter checks it).
//
// This file is compiled once per SIMD target: foreach_target.h includes it again for each.
#include <vw/Image/kernels/HwyTargets.h>  // the instruction sets every kernel file compiles for
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vw/Camera/BayerFilter.cc"
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include <vw/Camera/BayerFilter.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

// ---- Per target: the SIMD pair kernels ----------------------------------------------------

HWY_BEFORE_NAMESPACE();
namespace vw::camera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR && defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
/// Pairs k < n - n % lanes of one row: r[0..4] are the rows
/// -2 .. 2, each pointing at the chroma pixel of pair 0 (2 columns either side readable
/// beyond the last pair); out the RGB of that pixel. Returns the pairs done.
template <class T>
HWY_INLINE std::size_t pairs_simd(T const* const* r, T* HWY_RESTRICT out, std::size_t n, bool red_row) {
  using W = std::conditional_t<sizeof(T) == 1, uint16_t, uint32_t>;  // one pair per lane
  hn::ScalableTag<W> const dw;
  hn::Repartition<T, decltype(dw)> const dn;
  hn::RebindToSigned<decltype(dw)> const ds;
  constexpr int kBits = 8 * sizeof(T);
  std::size_t const N = hn::Lanes(dw);
  auto const low = hn::Set(dw, W(std::numeric_limits<T>::max()));
  auto const top = hn::Set(ds, hn::TFromD<decltype(ds)>(std::numeric_limits<T>::max()));
  auto const zero = hn::Zero(ds);
  auto const eight = hn::Set(ds, 8);
  T const *m2 = r[0], *m1 = r[1], *r0 = r[2], *p1 = r[3], *p2 = r[4];
  auto load = [&](T const* p) HWY_ATTR { return hn::BitCast(dw, hn::LoadU(dn, p)); };
  auto even = [&](auto v) HWY_ATTR { return hn::BitCast(ds, hn::And(v, low)); };       // chroma columns
  auto odd = [&](auto v) HWY_ATTR { return hn::BitCast(ds, hn::ShiftRight<kBits>(v)); };  // green columns
  // A sum in sixteenths, rounded (halves up) and saturated, as unsigned lanes.
  auto finish = [&](auto v) HWY_ATTR {
    return hn::BitCast(dw, hn::Min(hn::Max(hn::ShiftRight<4>(hn::Add(v, eight)), zero), top));
  };
  std::size_t k = 0;
  for (; k + N <= n; k += N) {
    std::size_t const o = 2 * k;
    // Row 0 at pairs k - 1, k, k + 1: chroma E, green O.
    auto const l0 = load(r0 + o - 2), c0 = load(r0 + o), q0 = load(r0 + o + 2);
    auto const E0m = even(l0), O0m = odd(l0), E0 = even(c0), O0 = odd(c0), E0p = even(q0), O0p = odd(q0);
    // Rows -1 and +1: above and below the chroma pixel is green (E), above the green one
    // the other chroma (O).
    auto const lm1 = load(m1 + o - 2), cm1 = load(m1 + o), qm1 = load(m1 + o + 2);
    auto const lp1 = load(p1 + o - 2), cp1 = load(p1 + o), qp1 = load(p1 + o + 2);
    auto const cm2 = load(m2 + o), cp2 = load(p2 + o);
    auto const v1c = hn::Add(even(cm1), even(cp1));   // chroma pixel: up + down
    auto const v1g = hn::Add(odd(cm1), odd(cp1));     // green pixel: up + down
    auto const dc = hn::Add(hn::Add(odd(lm1), odd(lp1)), v1g);     // chroma pixel: diagonals
    auto const dg = hn::Add(v1c, hn::Add(even(qm1), even(qp1)));   // green pixel: diagonals
    auto const v2c = hn::Add(even(cm2), even(cp2)), v2g = hn::Add(odd(cm2), odd(cp2));
    auto const h1c = hn::Add(O0m, O0), h2c = hn::Add(E0m, E0p);
    auto const h1g = hn::Add(E0, E0p), h2g = hn::Add(O0m, O0p);
    // Chroma pixel: G = 8c + 4(h1 + v1) - 2(h2 + v2); the other chroma 12c + 4d - 3(h2 + v2).
    auto const s2 = hn::Add(h2c, v2c), c8 = hn::ShiftLeft<3>(E0);
    auto const gc = hn::Sub(hn::Add(c8, hn::ShiftLeft<2>(hn::Add(h1c, v1c))), hn::ShiftLeft<1>(s2));
    auto const kd = hn::Sub(hn::Add(hn::Add(c8, hn::ShiftLeft<2>(E0)), hn::ShiftLeft<2>(dc)),
                            hn::Add(hn::ShiftLeft<1>(s2), s2));
    // Green pixel: the row's chroma 10g + 8h1 - 2d - 2h2 + v2; the other one with h, v swapped.
    auto const base = hn::Sub(hn::Add(hn::ShiftLeft<3>(O0), hn::ShiftLeft<1>(O0)), hn::ShiftLeft<1>(dg));
    auto const kh = hn::Add(hn::Sub(hn::Add(base, hn::ShiftLeft<3>(h1g)), hn::ShiftLeft<1>(h2g)), v2g);
    auto const kv = hn::Add(hn::Sub(hn::Add(base, hn::ShiftLeft<3>(v1g)), hn::ShiftLeft<1>(v2g)), h2g);
    // Back to pairs: chroma pixel in the low half, green pixel in the high half.
    auto const own = hn::BitCast(dn, hn::Or(hn::And(c0, low), hn::ShiftLeft<kBits>(finish(kh))));
    auto const grn = hn::BitCast(dn, hn::Or(finish(gc), hn::AndNot(low, c0)));
    auto const oth = hn::BitCast(dn, hn::Or(finish(kd), hn::ShiftLeft<kBits>(finish(kv))));
    if (red_row) hn::StoreInterleaved3(own, grn, oth, dn, out + 3 * o);
    else hn::StoreInterleaved3(oth, grn, own, dn, out + 3 * o);
  }
  return k;
}

/// All n >= lanes pairs: the last partial vector's worth is done as a whole vector ending
/// at the last pair, which writes some pairs twice with the same values.
template <class T>
HWY_INLINE std::size_t pairs_simd_all(T const* const* r, T* HWY_RESTRICT out, std::size_t n, bool red_row) {
  using W = std::conditional_t<sizeof(T) == 1, uint16_t, uint32_t>;
  std::size_t const N = hn::Lanes(hn::ScalableTag<W>());
  if (n < N) return 0;
  std::size_t const done = pairs_simd<T>(r, out, n, red_row);
  if (done == n) return n;
  std::size_t const back = n - N;
  T const* const rb[5] = {r[0] + 2 * back, r[1] + 2 * back, r[2] + 2 * back, r[3] + 2 * back, r[4] + 2 * back};
  pairs_simd<T>(rb, out + 6 * back, N, red_row);
  return n;
}

std::size_t bayer_pairs_u8(uint8_t const* const* r, uint8_t* HWY_RESTRICT out, std::size_t n, bool red_row) {
  return pairs_simd_all<uint8_t>(r, out, n, red_row);
}
std::size_t bayer_pairs_u16(uint16_t const* const* r, uint16_t* HWY_RESTRICT out, std::size_t n, bool red_row) {
  return pairs_simd_all<uint16_t>(r, out, n, red_row);
}
#else
// One-lane vectors cannot hold a pair (and a big-endian lane holds it the other way round):
// everything takes the scalar path.
std::size_t bayer_pairs_u8(uint8_t const* const*, uint8_t*, std::size_t, bool) { return 0; }
std::size_t bayer_pairs_u16(uint16_t const* const*, uint16_t*, std::size_t, bool) { return 0; }
#endif

} // namespace vw::camera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

// ---- Once: the scalar kernels, the row loop, the dispatch --------------------------------

#if HWY_ONCE
namespace vw {
namespace camera {
namespace detail {

HWY_EXPORT(bayer_pairs_u8);
HWY_EXPORT(bayer_pairs_u16);

int64_t bayer_simd_targets() { return HWY_TARGETS; }

namespace {

/// The type the kernels sum in (in sixteenths): wide enough for 28 * max + 16 * max.
template <class T>
using Acc = std::conditional_t<
    std::is_floating_point_v<T>, T,
    std::conditional_t<sizeof(T) == 1, int16_t,
                       std::conditional_t<sizeof(T) == 2, int32_t,
                                          std::conditional_t<sizeof(T) == 4, int64_t, double>>>>;

/// A sum in sixteenths as the channel type: rounded to nearest (halves up) and saturated for
/// integers, scaled for floating types.
template <class T, class A> inline T finish(A v) {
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

/// The 5x5 window of one pixel: at(dx, dy) is the sample at (x + dx, y + dy), as Acc<T>;
/// `self` is the sample itself, as T (a 64-bit one need not survive the trip through double).
/// The two kernels below return the pixel's (own chroma or G, G or this row's chroma, the
/// other chroma) as in the header's table.
template <class T, class At> inline void chroma_pixel(At const& at, T self, T& own, T& g, T& other) {
  using A = Acc<T>;
  A const c = at(0, 0);
  A const a1 = A(A(at(-1, 0) + at(1, 0)) + A(at(0, -1) + at(0, 1)));
  A const d = A(A(at(-1, -1) + at(1, -1)) + A(at(-1, 1) + at(1, 1)));
  A const s2 = A(A(at(-2, 0) + at(2, 0)) + A(at(0, -2) + at(0, 2)));
  own = self;
  g = finish<T>(A(A(8 * c + 4 * a1) - 2 * s2));
  other = finish<T>(A(A(12 * c + 4 * d) - 3 * s2));
}
template <class T, class At> inline void green_pixel(At const& at, T self, T& g, T& beside, T& above) {
  using A = Acc<T>;
  A const c = at(0, 0);
  A const d = A(A(at(-1, -1) + at(1, -1)) + A(at(-1, 1) + at(1, 1)));
  A const h1 = A(at(-1, 0) + at(1, 0)), v1 = A(at(0, -1) + at(0, 1));
  A const h2 = A(at(-2, 0) + at(2, 0)), v2 = A(at(0, -2) + at(0, 2));
  A const base = A(10 * c - 2 * d);
  g = self;
  beside = finish<T>(A(A(A(base + 8 * h1) - 2 * h2) + v2));
  above = finish<T>(A(A(A(base + 8 * v1) - 2 * v2) + h2));
}

/// One output pixel of the row; `at` reads its window.
template <class T, class At> inline void one_pixel(At const& at, T self, int colour, int beside, PixelRGB<T>& out) {
  if (colour == 1) green_pixel<T>(at, self, out[1], out[beside], out[2 - beside]);
  else chroma_pixel<T>(at, self, out[colour], out[1], out[2 - colour]);
}

template <class T>
std::size_t pairs_dispatch(T const* const* r, T* out, std::size_t n, bool red_row) {
  if constexpr (std::is_same_v<T, uint8_t>) return HWY_DYNAMIC_DISPATCH(bayer_pairs_u8)(r, out, n, red_row);
  else if constexpr (std::is_same_v<T, uint16_t>) return HWY_DYNAMIC_DISPATCH(bayer_pairs_u16)(r, out, n, red_row);
  else return 0;
}

} // namespace

template <class T>
void bayer_demosaic_rows(T const* const* rows, int32 c0, int32 c1, int32 cols, int32 x0, int32 w, int32 y0,
                         int32 h, BayerPattern pattern, PixelRGB<T>* out, std::ptrdiff_t ostride) {
  using A = Acc<T>;
  int32 const x1 = x0 + w;
  VW_DEBUG_ASSERT(c0 <= std::max(x0 - 2, 0) && c1 >= std::min(x1 + 2, cols),
                  LogicErr() << "bayer_demosaic_rows: columns [" << c0 << ", " << c1 << ") do not cover the region");
  // Columns [xa, xb) have their whole window inside the mosaic.
  int32 const xa = std::max(x0, 2), xb = std::max(xa, std::min(x1, cols - 2));
  for (int32 j = 0; j < h; ++j) {
    int32 const y = y0 + j;
    T const* const r[5] = {rows[j], rows[j + 1], rows[j + 2], rows[j + 3], rows[j + 4]};
    PixelRGB<T>* const orow = out + std::ptrdiff_t(j) * ostride;
    auto o = [&](int32 x) -> PixelRGB<T>& { return orow[x - x0]; };  // pixel x of the row
    // This row's chroma columns have parity pc, and its chroma is red or blue.
    int32 const pc = bayer_color(pattern, 0, y) == 1 ? 1 : 0;
    int const chroma = bayer_color(pattern, pc, y);
    auto pixel_at_edge = [&](int32 x) {
      auto at = [&](int dx, int dy) { return A(r[2 + dy][ReflectEdgeExtension::map(x + dx, cols) - c0]); };
      one_pixel<T>(at, r[2][x - c0], bayer_color(pattern, x, y), chroma, o(x));
    };
    auto pixel_inside = [&](int32 x) {
      auto at = [&](int dx, int dy) { return A(r[2 + dy][x + dx - c0]); };
      one_pixel<T>(at, r[2][x - c0], bayer_color(pattern, x, y), chroma, o(x));
    };
    for (int32 x = x0; x < std::min(xa, x1); ++x) pixel_at_edge(x);
    if (xa < xb) {
      int32 const xs = xa + ((xa - pc) & 1);  // the first pair's chroma column
      if (xs > xa) pixel_inside(xa);
      std::size_t const n = xs < xb ? std::size_t(xb - xs) / 2 : 0;
      T const* const rs[5] = {r[0] + (xs - c0), r[1] + (xs - c0), r[2] + (xs - c0), r[3] + (xs - c0),
                              r[4] + (xs - c0)};
      std::size_t k = n > 0 ? pairs_dispatch<T>(rs, reinterpret_cast<T*>(&o(xs)), n, chroma == 0) : 0;
      for (; k < n; ++k) {
        int32 const x = xs + 2 * int32(k);
        auto at = [&](int dx, int dy) { return A(r[2 + dy][x + dx - c0]); };
        auto at1 = [&](int dx, int dy) { return A(r[2 + dy][x + 1 + dx - c0]); };
        chroma_pixel<T>(at, r[2][x - c0], o(x)[chroma], o(x)[1], o(x)[2 - chroma]);
        green_pixel<T>(at1, r[2][x + 1 - c0], o(x + 1)[1], o(x + 1)[chroma], o(x + 1)[2 - chroma]);
      }
      for (int32 x = xs + 2 * int32(n); x < xb; ++x) pixel_inside(x);
    }
    for (int32 x = std::max(xb, x0); x < x1; ++x) pixel_at_edge(x);
  }
}

#define VW_BAYER_INSTANTIATE(T)                                                                               \
  template void bayer_demosaic_rows<T>(T const* const*, int32, int32, int32, int32, int32, int32, int32,      \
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
#endif // HWY_ONCE
