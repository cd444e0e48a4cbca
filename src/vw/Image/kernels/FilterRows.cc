// The filters' row kernels of <vw/Image/RowKernels.h>, for float and double, compiled once per
// instruction set of HwyTargets.h (foreach_target.h includes this file again for each) and
// dispatched at run time. Every value is computed with the operations and order RowKernels.h
// states, so the vector body, the scalar tail and each instruction set give identical bits.
// Sums are kept in registers across the taps (U vectors at once): loading each tap's vector
// once per block is what makes a filter fast; a compiler left to vectorize the tap loop tends
// to vectorize the wrong loop, with gathers.
#include <vw/Image/kernels/HwyTargets.h>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vw/Image/kernels/FilterRows.cc"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <vw/Image/RowKernels.h>

#include <cstddef>

HWY_BEFORE_NAMESPACE();
namespace vw::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// out[i] for i in [i0, i0 + U lanes): U vectors of sums across the taps.
template <class F, int U>
HWY_INLINE void weighted_block(F* out, F const* const* src, F const* w, int32 n, int sym, std::ptrdiff_t i0) {
  hn::ScalableTag<F> const d;
  using V = hn::Vec<decltype(d)>;
  std::ptrdiff_t const W = std::ptrdiff_t(hn::Lanes(d));
  V acc[U];
  if (sym == 0) {
    V const w0 = hn::Set(d, w[0]);
    for (int u = 0; u < U; ++u) acc[u] = hn::Mul(w0, hn::LoadU(d, src[0] + i0 + u * W));
    for (int32 k = 1; k < n; ++k) {
      V const wk = hn::Set(d, w[k]);
      F const* a = src[k] + i0;
      for (int u = 0; u < U; ++u) acc[u] = hn::Add(acc[u], hn::Mul(wk, hn::LoadU(d, a + u * W)));
    }
  } else {
    int32 const h = n / 2;
    if (n % 2) {
      V const wh = hn::Set(d, w[h]);
      for (int u = 0; u < U; ++u) acc[u] = hn::Mul(wh, hn::LoadU(d, src[h] + i0 + u * W));
    } else {
      for (int u = 0; u < U; ++u) acc[u] = hn::Zero(d);
    }
    for (int32 k = 0; k < h; ++k) {
      V const wk = hn::Set(d, w[k]);
      F const* a = src[k] + i0;
      F const* b = src[n - 1 - k] + i0;
      if (sym > 0)
        for (int u = 0; u < U; ++u)
          acc[u] = hn::Add(acc[u], hn::Mul(wk, hn::Add(hn::LoadU(d, a + u * W), hn::LoadU(d, b + u * W))));
      else
        for (int u = 0; u < U; ++u)
          acc[u] = hn::Add(acc[u], hn::Mul(wk, hn::Sub(hn::LoadU(d, a + u * W), hn::LoadU(d, b + u * W))));
    }
  }
  for (int u = 0; u < U; ++u) hn::StoreU(acc[u], d, out + i0 + u * W);
}

/// One value, with weighted_block's operations in its order.
template <class F> HWY_INLINE F weighted_value(F const* const* src, F const* w, int32 n, int sym, std::ptrdiff_t i) {
  F acc;
  if (sym == 0) {
    acc = w[0] * src[0][i];
    for (int32 k = 1; k < n; ++k) acc += w[k] * src[k][i];
    return acc;
  }
  int32 const h = n / 2;
  acc = n % 2 ? w[h] * src[h][i] : F(0);
  for (int32 k = 0; k < h; ++k)
    acc += w[k] * (sym > 0 ? src[k][i] + src[n - 1 - k][i] : src[k][i] - src[n - 1 - k][i]);
  return acc;
}

template <class F>
HWY_INLINE void weighted_sum_t(F* out, F const* const* src, F const* w, int32 n, int sym, std::ptrdiff_t len) {
  std::ptrdiff_t const W = std::ptrdiff_t(hn::Lanes(hn::ScalableTag<F>()));
  std::ptrdiff_t i = 0;
  for (; i + 8 * W <= len; i += 8 * W) weighted_block<F, 8>(out, src, w, n, sym, i);
  for (; i + 2 * W <= len; i += 2 * W) weighted_block<F, 2>(out, src, w, n, sym, i);
  for (; i + W <= len; i += W) weighted_block<F, 1>(out, src, w, n, sym, i);
  for (; i < len; ++i) out[i] = weighted_value(src, w, n, sym, i);
}

/// Two output rows: every input vector loaded serves both (see RowKernels.h for the order).
template <class F, int U>
HWY_INLINE void weighted_block2(F* out0, F* out1, F const* const* src, FilterPair<F> const* pairs, int32 kw,
                                int32 kh, std::ptrdiff_t i0) {
  hn::ScalableTag<F> const d;
  using V = hn::Vec<decltype(d)>;
  std::ptrdiff_t const W = std::ptrdiff_t(hn::Lanes(d));
  V a0[U], a1[U], v[U];
  auto load = [&](int32 e) {
    for (int u = 0; u < U; ++u) v[u] = hn::LoadU(d, src[e] + i0 + u * W);
  };
  load(0);
  V w0 = hn::Set(d, pairs[0].w0);
  for (int u = 0; u < U; ++u) a0[u] = hn::Mul(w0, v[u]);
  for (int32 e = 1; e < kw; ++e) {  // the first input row: first output row only
    load(e);
    w0 = hn::Set(d, pairs[e].w0);
    for (int u = 0; u < U; ++u) a0[u] = hn::Add(a0[u], hn::Mul(w0, v[u]));
  }
  load(kw);  // the first tap of the second output row
  w0 = hn::Set(d, pairs[kw].w0);
  V w1 = hn::Set(d, pairs[kw].w1);
  for (int u = 0; u < U; ++u) a0[u] = hn::Add(a0[u], hn::Mul(w0, v[u])), a1[u] = hn::Mul(w1, v[u]);
  int32 const mid_end = kw * kh;
  for (int32 e = kw + 1; e < mid_end; ++e) {
    load(e);
    w0 = hn::Set(d, pairs[e].w0);
    w1 = hn::Set(d, pairs[e].w1);
    for (int u = 0; u < U; ++u) a0[u] = hn::Add(a0[u], hn::Mul(w0, v[u])), a1[u] = hn::Add(a1[u], hn::Mul(w1, v[u]));
  }
  for (int32 e = mid_end; e < mid_end + kw; ++e) {  // the last input row: second output row only
    load(e);
    w1 = hn::Set(d, pairs[e].w1);
    for (int u = 0; u < U; ++u) a1[u] = hn::Add(a1[u], hn::Mul(w1, v[u]));
  }
  for (int u = 0; u < U; ++u) hn::StoreU(a0[u], d, out0 + i0 + u * W);
  for (int u = 0; u < U; ++u) hn::StoreU(a1[u], d, out1 + i0 + u * W);
}

template <class F>
HWY_INLINE void weighted_sum2_t(F* out0, F* out1, F const* const* src, FilterPair<F> const* pairs, int32 kw,
                                int32 kh, std::ptrdiff_t len) {
  std::ptrdiff_t const W = std::ptrdiff_t(hn::Lanes(hn::ScalableTag<F>()));
  std::ptrdiff_t i = 0;
  for (; i + 4 * W <= len; i += 4 * W) weighted_block2<F, 4>(out0, out1, src, pairs, kw, kh, i);
  for (; i + W <= len; i += W) weighted_block2<F, 1>(out0, out1, src, pairs, kw, kh, i);
  int32 const n = kw * (kh + 1);
  for (; i < len; ++i) {
    F s0 = pairs[0].w0 * src[0][i];
    for (int32 e = 1; e < kw * kh; ++e) s0 += pairs[e].w0 * src[e][i];
    F s1 = pairs[kw].w1 * src[kw][i];
    for (int32 e = kw + 1; e < n; ++e) s1 += pairs[e].w1 * src[e][i];
    out0[i] = s0;
    out1[i] = s1;
  }
}

// The exported, non-template entry points (HWY_EXPORT takes plain function names).
void WeightedSumF(float* out, float const* const* src, float const* w, int32 n, int sym, std::ptrdiff_t len) {
  weighted_sum_t(out, src, w, n, sym, len);
}
void WeightedSumD(double* out, double const* const* src, double const* w, int32 n, int sym, std::ptrdiff_t len) {
  weighted_sum_t(out, src, w, n, sym, len);
}
void WeightedSum2F(float* out0, float* out1, float const* const* src, FilterPair<float> const* pairs, int32 kw,
                   int32 kh, std::ptrdiff_t len) {
  weighted_sum2_t(out0, out1, src, pairs, kw, kh, len);
}
void WeightedSum2D(double* out0, double* out1, double const* const* src, FilterPair<double> const* pairs,
                   int32 kw, int32 kh, std::ptrdiff_t len) {
  weighted_sum2_t(out0, out1, src, pairs, kw, kh, len);
}

} // namespace vw::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vw::detail {

HWY_EXPORT(WeightedSumF);
HWY_EXPORT(WeightedSumD);
HWY_EXPORT(WeightedSum2F);
HWY_EXPORT(WeightedSum2D);

void weighted_sum(float* out, float const* const* src, float const* w, int32 n, int sym, std::ptrdiff_t len) {
  HWY_DYNAMIC_DISPATCH(WeightedSumF)(out, src, w, n, sym, len);
}
void weighted_sum(double* out, double const* const* src, double const* w, int32 n, int sym, std::ptrdiff_t len) {
  HWY_DYNAMIC_DISPATCH(WeightedSumD)(out, src, w, n, sym, len);
}
void weighted_sum2(float* out0, float* out1, float const* const* src, FilterPair<float> const* pairs, int32 kw,
                   int32 kh, std::ptrdiff_t len) {
  HWY_DYNAMIC_DISPATCH(WeightedSum2F)(out0, out1, src, pairs, kw, kh, len);
}
void weighted_sum2(double* out0, double* out1, double const* const* src, FilterPair<double> const* pairs,
                   int32 kw, int32 kh, std::ptrdiff_t len) {
  HWY_DYNAMIC_DISPATCH(WeightedSum2D)(out0, out1, src, pairs, kw, kh, len);
}

} // namespace vw::detail
#endif // HWY_ONCE
