// The kernels of GradientRows.h, once per instruction set (foreach_target.h includes this
// file again for each). The arctangent is a branch-free odd polynomial on [0, 1] with the
// octant folded in by selects: per-pixel branches on the gradient's signs mispredict.
#include <vw/Image/kernels/HwyTargets.h>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vw/InterestPoint/detail/GradientRows.cc"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <vw/InterestPoint/detail/GradientRows.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace vw::ip::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void GradientRow(float const* above, float const* mid, float const* below, float* mag, float* ang,
                 std::ptrdiff_t len) {
  hn::ScalableTag<float> const d;
  std::ptrdiff_t const W = std::ptrdiff_t(hn::Lanes(d));
  auto const zero = hn::Zero(d), tiny = hn::Set(d, 1e-30f);
  auto const c3 = hn::Set(d, -0.0464964749f), c2 = hn::Set(d, 0.15931422f), c1 = hn::Set(d, -0.327622764f);
  auto const half_pi = hn::Set(d, 1.57079637f), pi = hn::Set(d, 3.14159274f), two_pi = hn::Set(d, 6.28318531f);
  std::ptrdiff_t i = 0;
  for (; i + W <= len; i += W) {
    auto const gx = hn::Sub(hn::LoadU(d, mid + i + 1), hn::LoadU(d, mid + i - 1));
    auto const gy = hn::Sub(hn::LoadU(d, below + i), hn::LoadU(d, above + i));
    hn::StoreU(hn::Sqrt(hn::Add(hn::Mul(gx, gx), hn::Mul(gy, gy))), d, mag + i);
    auto const ax = hn::Abs(gx), ay = hn::Abs(gy);
    auto const a = hn::Div(hn::Min(ax, ay), hn::Add(hn::Max(ax, ay), tiny));
    auto const s = hn::Mul(a, a);
    auto r = hn::Add(hn::Mul(hn::Mul(hn::Add(hn::Mul(hn::Add(hn::Mul(c3, s), c2), s), c1), s), a), a);
    r = hn::IfThenElse(hn::Gt(ay, ax), hn::Sub(half_pi, r), r);
    r = hn::IfThenElse(hn::Lt(gx, zero), hn::Sub(pi, r), r);
    r = hn::IfThenElse(hn::Lt(gy, zero), hn::Sub(two_pi, r), r);  // atan2 < 0 -> + 2 pi
    r = hn::IfThenElse(hn::Ge(r, two_pi), zero, r);
    hn::StoreU(r, d, ang + i);
  }
  for (; i < len; ++i) {
    float const gx = mid[i + 1] - mid[i - 1], gy = below[i] - above[i];
    mag[i] = std::sqrt(gx * gx + gy * gy);
    float const ax = std::abs(gx), ay = std::abs(gy);
    float const a = std::min(ax, ay) / (std::max(ax, ay) + 1e-30f), s = a * a;
    float r = ((-0.0464964749f * s + 0.15931422f) * s - 0.327622764f) * s * a + a;
    if (ay > ax) r = 1.57079637f - r;
    if (gx < 0) r = 3.14159274f - r;
    if (gy < 0) r = 6.28318531f - r;
    ang[i] = r >= 6.28318531f ? 0.f : r;
  }
}

int32 ExtremaRow(float const* const* rows, float threshold, int32 len, int32* out) {
  hn::ScalableTag<float> const d;
  int32 const W = int32(hn::Lanes(d));
  auto const hi = hn::Set(d, threshold), lo = hn::Set(d, -threshold);
  int32 n = 0;
  int32 i = 0;
  for (; i + W <= len; i += W) {
    auto const c = hn::LoadU(d, rows[4] + i);
    auto mx = c, mn = c;
    for (int k = 0; k < 9; ++k)
      for (int dx = -1; dx <= 1; ++dx) {
        auto const v = hn::LoadU(d, rows[k] + i + dx);
        mx = hn::Max(mx, v);
        mn = hn::Min(mn, v);
      }
    auto const m = hn::Or(hn::And(hn::Gt(c, hi), hn::Ge(c, mx)), hn::And(hn::Lt(c, lo), hn::Le(c, mn)));
    if (hn::AllFalse(d, m)) continue;
    uint8_t bits[8] = {};
    hn::StoreMaskBits(d, m, bits);
    for (int32 l = 0; l < W; ++l)
      if (bits[l >> 3] & (1 << (l & 7))) out[n++] = i + l;
  }
  for (; i < len; ++i) {
    float const c = rows[4][i];
    float mx = c, mn = c;
    for (int k = 0; k < 9; ++k)
      for (int dx = -1; dx <= 1; ++dx) mx = std::max(mx, rows[k][i + dx]), mn = std::min(mn, rows[k][i + dx]);
    if ((c > threshold && c >= mx) || (c < -threshold && c <= mn)) out[n++] = i;
  }
  return n;
}

} // namespace vw::ip::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vw::ip::detail {

HWY_EXPORT(GradientRow);
HWY_EXPORT(ExtremaRow);

int32 extrema_row(float const* const* rows, float threshold, int32 len, int32* out) {
  return HWY_DYNAMIC_DISPATCH(ExtremaRow)(rows, threshold, len, out);
}

void gradient_row(float const* above, float const* mid, float const* below, float* mag, float* ang,
                  std::ptrdiff_t len) {
  HWY_DYNAMIC_DISPATCH(GradientRow)(above, mid, below, mag, ang, len);
}

} // namespace vw::ip::detail
#endif // HWY_ONCE
