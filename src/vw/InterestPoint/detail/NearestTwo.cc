// The brute-force candidate search of NearestTwo.h, compiled once per instruction set of
// vw/Image/kernels/HwyTargets.h (foreach_target.h includes this file again for each) and
// dispatched at run time. A block of Q queries meets one panel of 16 train descriptors:
// Q x 16 dot products are accumulated in registers over the dimensions (each panel load
// serves Q queries, each broadcast query value 16 train rows), then turned into squared
// distances |q|^2 + |t|^2 - 2 q.t and kept, per column, as the two smallest so far.
#include <vw/Image/kernels/HwyTargets.h>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vw/InterestPoint/detail/NearestTwo.cc"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <vw/InterestPoint/detail/NearestTwo.h>

#include <cstddef>
#include <cstdint>
#include <limits>

HWY_BEFORE_NAMESPACE();
namespace vw::ip::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

constexpr std::size_t W = NearestTwoTrain::panel_width;

template <int Q>
HWY_INLINE void nearest_block(float const* queries, float const* qnorm, std::size_t dims, float const* packed,
                              float const* tnorm, std::size_t panels, int32_t* out, float* out_dist) {
  hn::ScalableTag<float> const d;
  hn::RebindToSigned<decltype(d)> const di;
  using VF = hn::Vec<decltype(d)>;
  using VI = hn::Vec<decltype(di)>;
  constexpr std::size_t L = hn::MaxLanes(d);
  static_assert(W % L == 0, "a panel is a whole number of vectors");
  constexpr int V = int(W / L);

  VF best1[Q][V], best2[Q][V];
  VI idx1[Q][V], idx2[Q][V];
  VF const inf = hn::Set(d, std::numeric_limits<float>::infinity());
  for (int q = 0; q < Q; ++q)
    for (int v = 0; v < V; ++v) best1[q][v] = best2[q][v] = inf, idx1[q][v] = idx2[q][v] = hn::Set(di, -1);
  VF qn[Q];
  for (int q = 0; q < Q; ++q) qn[q] = hn::Set(d, qnorm[q]);
  VF const two = hn::Set(d, 2.0f);

  for (std::size_t p = 0; p < panels; ++p) {
    float const* panel = packed + p * dims * W;
    VF acc[Q][V];
    for (int q = 0; q < Q; ++q)
      for (int v = 0; v < V; ++v) acc[q][v] = hn::Zero(d);
    for (std::size_t k = 0; k < dims; ++k) {
      VF t[V];
      for (int v = 0; v < V; ++v) t[v] = hn::LoadU(d, panel + k * W + v * L);
      for (int q = 0; q < Q; ++q) {
        VF const s = hn::Set(d, queries[q * dims + k]);
        for (int v = 0; v < V; ++v) acc[q][v] = hn::MulAdd(s, t[v], acc[q][v]);
      }
    }
    for (int v = 0; v < V; ++v) {
      VF const tn = hn::LoadU(d, tnorm + p * W + v * L);
      VI const index = hn::Add(hn::Set(di, int32_t(p * W + v * L)), hn::Iota(di, 0));
      for (int q = 0; q < Q; ++q) {
        VF const dist = hn::NegMulAdd(two, acc[q][v], hn::Add(qn[q], tn));
        auto const lt1 = dist < best1[q][v];  // strict: an equal, later column loses
        auto const lt2 = dist < best2[q][v];
        auto const ilt1 = hn::RebindMask(di, lt1);
        auto const ilt2 = hn::RebindMask(di, lt2);
        best2[q][v] = hn::IfThenElse(lt1, best1[q][v], hn::IfThenElse(lt2, dist, best2[q][v]));
        idx2[q][v] = hn::IfThenElse(ilt1, idx1[q][v], hn::IfThenElse(ilt2, index, idx2[q][v]));
        best1[q][v] = hn::IfThenElse(lt1, dist, best1[q][v]);
        idx1[q][v] = hn::IfThenElse(ilt1, index, idx1[q][v]);
      }
    }
  }
  for (int q = 0; q < Q; ++q)
    for (int v = 0; v < V; ++v) {
      hn::StoreU(idx1[q][v], di, out + q * 2 * W + v * L);
      hn::StoreU(idx2[q][v], di, out + q * 2 * W + W + v * L);
      hn::StoreU(best1[q][v], d, out_dist + q * 2 * W + v * L);
      hn::StoreU(best2[q][v], d, out_dist + q * 2 * W + W + v * L);
    }
}

void NearestCandidates(float const* queries, float const* qnorm, std::size_t m, std::size_t dims,
                       float const* packed, float const* tnorm, std::size_t panels, int32_t* out, float* out_dist) {
  // Four queries at once where a panel is one or two vectors (AVX2, AVX-512); two where it is
  // four (SSE4, NEON), whose 16 registers would not hold four queries' sums.
  constexpr int Q = W / hn::MaxLanes(hn::ScalableTag<float>()) >= 4 ? 2 : 4;
  std::size_t i = 0;
  for (; i + Q <= m; i += Q)
    nearest_block<Q>(queries + i * dims, qnorm + i, dims, packed, tnorm, panels, out + i * 2 * W, out_dist + i * 2 * W);
  for (; i < m; ++i)
    nearest_block<1>(queries + i * dims, qnorm + i, dims, packed, tnorm, panels, out + i * 2 * W, out_dist + i * 2 * W);
}

} // namespace vw::ip::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <vector>

namespace vw::ip::detail {

HWY_EXPORT(NearestCandidates);

constexpr std::size_t W = NearestTwoTrain::panel_width;

namespace {
float squared_norm(float const* v, std::size_t n) {
  float s = 0;
  for (std::size_t k = 0; k < n; ++k) s += v[k] * v[k];
  return s;
}
} // namespace

NearestTwoTrain::NearestTwoTrain(float const* rows, std::size_t n, std::size_t dims)
  : m_size(n), m_dims(dims), m_panels((n + W - 1) / W), m_packed(m_panels * dims * W, 0.0f),
    m_norms(m_panels * W, std::numeric_limits<float>::infinity()) {  // padding never wins
  for (std::size_t j = 0; j < n; ++j) {
    float* panel = m_packed.data() + (j / W) * dims * W + j % W;
    for (std::size_t k = 0; k < dims; ++k) panel[k * W] = rows[j * dims + k];
    m_norms[j] = squared_norm(rows + j * dims, dims);
    if (m_norms[j] > m_max_norm) m_max_norm = m_norms[j];
  }
}

void NearestTwoTrain::find(float const* queries, std::size_t m, int32_t* out, float* out_dist,
                           float* query_norms) const {
  for (std::size_t i = 0; i < m; ++i) query_norms[i] = squared_norm(queries + i * m_dims, m_dims);
  HWY_DYNAMIC_DISPATCH(NearestCandidates)(queries, query_norms, m, m_dims, m_packed.data(), m_norms.data(),
                                          m_panels, out, out_dist);
}

} // namespace vw::ip::detail
#endif // HWY_ONCE
