// Path aggregation of the semi-global matchers. Each path cost follows Hirschmüller's
// recursion L(p, d) = C(p, d) + min(L(q, d), L(q, d ± 1) + P1, min_k L(q, k) + P2) − min_k L(q, k)
// from the previous pixel q on the path; MGM (Facciolo, Franchis, Meinhardt 2015) averages
// that term over two already-visited neighbours of p. A group of four paths shares one
// raster scan (the forward group top-down and left to right, the backward one the reverse),
// keeping only the previous and current rows' path costs, with an INF guard label on either
// side of each pixel's labels so that d ± 1 needs no test. The step loops are plain uint16
// loops in Google Highway vectors of up to 16 lanes; the whole scan is compiled once per
// instruction set of HwyTargets.h (foreach_target.h includes this file again for each) and
// dispatched at run time, so the steps inline into it.
#include <vw/Image/kernels/HwyTargets.h>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vw/Stereo/detail/SemiGlobalAggregate.cc"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <vw/Stereo/detail/SemiGlobalAggregate.h>

#include <vw/Core/ThreadPool.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

HWY_BEFORE_NAMESPACE();
namespace vw::stereo::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

constexpr uint16 kInf = 0x3FFF;  // an absent label: above any path cost, and INF + P1 fits
constexpr int32 Q = kLabelQuantum;

#define VW_SGM_INLINE HWY_INLINE

using D16 = hn::CappedTag<uint16_t, Q>;  // Q divides by its lane count on every target
using D8 = hn::Rebind<uint8_t, D16>;

// One path step over a row of w labels (a multiple of Q; 1-D search): a[-1..w] are q's
// costs aligned with p's labels (INF where q has none). Writes l (INF at phantoms) and adds
// it to s; returns min l.
VW_SGM_INLINE uint16 sgm_step(uint8 const* c, uint16 const* a, int32 w, uint16 amin, uint16 p1, uint16 p2,
                              uint16* l, uint16* s) {
  D16 const d;
  D8 const d8;
  auto const vp1 = hn::Set(d, p1), vbase = hn::Set(d, uint16(amin + p2)), vmin = hn::Set(d, amin);
  auto const inf = hn::Set(d, kInf), phantom = hn::Set(d, uint16(kPhantomCost));
  auto acc = inf;
  for (int32 i = 0; i < w; i += int32(hn::Lanes(d))) {
    auto const side = hn::Add(hn::Min(hn::LoadU(d, a + i - 1), hn::LoadU(d, a + i + 1)), vp1);
    auto const m = hn::Sub(hn::Min(hn::Min(hn::LoadU(d, a + i), side), vbase), vmin);
    auto const c16 = hn::PromoteTo(d, hn::LoadU(d8, c + i));
    auto const v = hn::IfThenElse(hn::Eq(c16, phantom), inf, hn::Add(c16, m));
    hn::StoreU(v, d, l + i);
    hn::StoreU(hn::Add(hn::LoadU(d, s + i), v), d, s + i);
    acc = hn::Min(acc, v);
  }
  return hn::GetLane(hn::MinOfLanes(d, acc));
}

// The MGM step: the mean (rounded down) of the terms from q (a) and from q2 (b).
VW_SGM_INLINE uint16 mgm_step(uint8 const* c, uint16 const* a, uint16 amin, uint16 ap2, uint16 const* b, uint16 bmin,
                              uint16 bp2, int32 w, uint16 p1, uint16* l, uint16* s) {
  D16 const d;
  D8 const d8;
  auto const vp1 = hn::Set(d, p1);
  auto const abase = hn::Set(d, uint16(amin + ap2)), amin_v = hn::Set(d, amin);
  auto const bbase = hn::Set(d, uint16(bmin + bp2)), bmin_v = hn::Set(d, bmin);
  auto const inf = hn::Set(d, kInf), phantom = hn::Set(d, uint16(kPhantomCost));
  auto acc = inf;
  for (int32 i = 0; i < w; i += int32(hn::Lanes(d))) {
    auto const sa = hn::Add(hn::Min(hn::LoadU(d, a + i - 1), hn::LoadU(d, a + i + 1)), vp1);
    auto const ma = hn::Sub(hn::Min(hn::Min(hn::LoadU(d, a + i), sa), abase), amin_v);
    auto const sb = hn::Add(hn::Min(hn::LoadU(d, b + i - 1), hn::LoadU(d, b + i + 1)), vp1);
    auto const mb = hn::Sub(hn::Min(hn::Min(hn::LoadU(d, b + i), sb), bbase), bmin_v);
    auto const c16 = hn::PromoteTo(d, hn::LoadU(d8, c + i));
    auto const v = hn::IfThenElse(hn::Eq(c16, phantom), inf, hn::Add(c16, hn::ShiftRight<1>(hn::Add(ma, mb))));
    hn::StoreU(v, d, l + i);
    hn::StoreU(hn::Add(hn::LoadU(d, s + i), v), d, s + i);
    acc = hn::Min(acc, v);
  }
  return hn::GetLane(hn::MinOfLanes(d, acc));
}

// The first pixel of a path: L = C.
VW_SGM_INLINE uint16 first_step(uint8 const* c, int32 w, uint16* l, uint16* s) {
  D16 const d;
  D8 const d8;
  auto const inf = hn::Set(d, kInf), phantom = hn::Set(d, uint16(kPhantomCost));
  auto acc = inf;
  for (int32 i = 0; i < w; i += int32(hn::Lanes(d))) {
    auto const c16 = hn::PromoteTo(d, hn::LoadU(d8, c + i));
    auto const v = hn::IfThenElse(hn::Eq(c16, phantom), inf, c16);
    hn::StoreU(v, d, l + i);
    hn::StoreU(hn::Add(hn::LoadU(d, s + i), v), d, s + i);
    acc = hn::Min(acc, v);
  }
  return hn::GetLane(hn::MinOfLanes(d, acc));
}

// dst[0, n) = INF (n a multiple of Q), then dst[k] = src[k + off] for k in [lo, hi): a
// neighbour's costs moved onto p's labels. Reads up to Q - 1 values past src + hi + off (the
// row buffers are padded for it).
VW_SGM_INLINE void align_into(uint16* dst, int32 n, uint16 const* src, int32 off, int32 lo, int32 hi) {
  D16 const d;
  int32 const lanes = int32(hn::Lanes(d));
  auto const inf = hn::Set(d, kInf);
  for (int32 i = 0; i < n; i += lanes) hn::StoreU(inf, d, dst + i);
  for (int32 k = lo; k < hi; k += lanes) hn::BlendedStore(hn::LoadU(d, src + (k + off)), hn::FirstN(d, std::size_t(hi - k)), d, dst + k);
}

// The 2-D search's term from one neighbour for one row of labels: a is q's row at p's dy,
// up and down its rows at dy ∓ 1 (all aligned, INF-guarded); adds the term to m.
VW_SGM_INLINE void term_2d(uint16 const* a, uint16 const* up, uint16 const* down, int32 n, uint16 amin, uint16 p1,
                           uint16 p2, uint16* m) {
  uint16 const base = uint16(amin + p2);
  for (int32 i = 0; i < n; ++i) {
    uint16 const side = uint16(std::min(std::min(a[i - 1], a[i + 1]), std::min(up[i], down[i])) + p1);
    m[i] = uint16(m[i] + (std::min(std::min(a[i], side), base) - amin));
  }
}

// A path: its previous pixel q = p + q1, and for MGM the second one p + q2 (both already
// visited in the scan order of its group).
struct Path {
  int32 q1x, q1y, q2x, q2y;
};

// The path costs of one row for one path: each pixel's labels with a guard on either side
// of each of its dy rows, and each pixel's minimum.
struct RowCosts {
  std::vector<uint16> cost;
  std::vector<uint16> min;
};

class GroupScan {
public:
  GroupScan(RaggedVolume const& v, uint8 const* cost, ImageView<float> const& intensity, AggregateParams const& p,
            bool backward, uint16* sum)
      : m_v(v), m_cost(cost), m_intensity(intensity), m_p(p), m_backward(backward), m_sum(sum) {
    int32 const s = backward ? 1 : -1;  // predecessor offsets: forward reads left and above
    m_paths.push_back({s, 0, 0, s});     // horizontal, second neighbour above
    m_paths.push_back({0, s, s, 0});     // vertical, second neighbour to the side
    if (p.paths == 8) {
      m_paths.push_back({s, s, -s, s});  // diagonal, second neighbour the other diagonal
      m_paths.push_back({-s, s, s, s});
    }
    int64 widest = 0, max_n = 0;
    for (int32 y = 0; y < v.rows; ++y) widest = std::max(widest, guarded_offsets(y, m_scratch_offsets));
    for (LabelBox const& b : v.box) max_n = std::max<int64>(max_n, b.stride() + 2);
    for (std::size_t k = 0; k < m_paths.size(); ++k)
      for (RowCosts* r : {&m_prev[k], &m_cur[k]}) r->cost.assign(std::size_t(widest) + 2 * Q, kInf), r->min.assign(v.cols, 0);
    m_inf.assign(std::size_t(max_n) + 2 * Q, kInf);
    for (auto& t : m_tmp) t.assign(std::size_t(max_n) + 2 * Q, kInf);
    m_term.assign(std::size_t(max_n), 0);
    m_one_d = true;
    for (LabelBox const& b : v.box) m_one_d = m_one_d && b.ny == 1;
  }

  VW_SGM_INLINE void run() {
    int32 const rows = m_v.rows;
    std::vector<int64> prev_off, cur_off;
    for (int32 r = 0; r < rows; ++r) {
      int32 const y = m_backward ? rows - 1 - r : r;
      guarded_offsets(y, cur_off);
      for (int32 c = 0; c < m_v.cols; ++c) {
        int32 const x = m_backward ? m_v.cols - 1 - c : c;
        for (std::size_t k = 0; k < m_paths.size(); ++k) step(k, x, y, prev_off, cur_off);
      }
      std::swap(prev_off, cur_off);
      for (std::size_t k = 0; k < m_paths.size(); ++k) std::swap(m_prev[k], m_cur[k]);
    }
  }

private:
  // Each pixel's place in a row of path costs (its dy rows of nx + 2); returns the total.
  int64 guarded_offsets(int32 y, std::vector<int64>& off) const {
    off.resize(std::size_t(m_v.cols) + 1);
    int64 total = 0;
    for (int32 x = 0; x < m_v.cols; ++x) {
      LabelBox const& b = m_v.at(x, y);
      off[x] = total;
      total += int64(b.ny) * (b.stride() + 2);
    }
    off[m_v.cols] = total;
    return total;
  }

  uint16 p2_between(int32 x, int32 y, int32 qx, int32 qy) const {
    if (m_p.p2_gradient_scale <= 0 || m_intensity.cols() == 0) return m_p.p2;
    float const d = std::abs(m_intensity(x, y) - m_intensity(qx, qy));
    float const p2 = float(m_p.p2) / (1.0f + m_p.p2_gradient_scale * d);
    return uint16(std::max<float>(float(m_p.p1), std::floor(p2)));
  }

  // q's path costs at label row dy, aligned with labels [x0 - 1, x0 + nx] (INF outside q's
  // labels), pointing at label x0.
  VW_SGM_INLINE uint16 const* aligned(RowCosts const& row, std::vector<int64> const& off, int32 qx, LabelBox const& q, int32 dy,
                        int32 x0, int32 nx, std::vector<uint16>& tmp) const {
    if (dy < q.y0 || dy >= q.y0 + q.ny) return m_inf.data() + 1;
    uint16 const* qrow = row.cost.data() + off[qx] + int64(dy - q.y0) * (q.stride() + 2) + 1;
    if (q.x0 == x0 && q.nx == nx) return qrow;
    // tmp[k] holds label x0 - 1 + k; the labels of q that fall on [x0 - 1, x0 + nx].
    int32 const lo = std::max(x0 - 1, q.x0), hi = std::max(lo, std::min(x0 + nx + 1, q.x0 + q.nx));
    align_into(tmp.data(), (nx + 2 + Q - 1) / Q * Q, qrow, x0 - 1 - q.x0, lo - (x0 - 1), hi - (x0 - 1));
    return tmp.data() + 1;
  }

  bool inside(int32 x, int32 y) const { return x >= 0 && y >= 0 && x < m_v.cols && y < m_v.rows; }

  VW_SGM_INLINE void step(std::size_t k, int32 x, int32 y, std::vector<int64> const& prev_off, std::vector<int64> const& cur_off) {
    Path const& path = m_paths[k];
    LabelBox const& b = m_v.at(x, y);
    uint8 const* c = m_cost + m_v.start(x, y);
    uint16* s = m_sum + m_v.start(x, y);
    uint16* l = m_cur[k].cost.data() + cur_off[x];
    // A neighbour: in this row (cur) or the previous one; absent outside the image.
    struct Nb {
      bool ok;
      int32 x, y;
      RowCosts const* row;
      std::vector<int64> const* off;
    };
    auto neighbour = [&](int32 ox, int32 oy) {
      int32 const qx = x + ox, qy = y + oy;
      if (!inside(qx, qy)) return Nb{false, 0, 0, nullptr, nullptr};
      return oy == 0 ? Nb{true, qx, qy, &m_cur[k], &cur_off} : Nb{true, qx, qy, &m_prev[k], &prev_off};
    };
    Nb n1 = neighbour(path.q1x, path.q1y);
    Nb n2 = m_p.mgm ? neighbour(path.q2x, path.q2y) : Nb{false, 0, 0, nullptr, nullptr};
    if (!n1.ok) std::swap(n1, n2);  // MGM at an edge: the one neighbour there is
    int32 const nx = b.nx, w = b.stride();
    uint16 lmin = kInf;
    if (m_one_d) {
      l[0] = kInf, l[w + 1] = kInf;
      if (!n1.ok) {
        lmin = first_step(c, w, l + 1, s);
      } else {
        LabelBox const& q1 = m_v.at(n1.x, n1.y);
        uint16 const* a = aligned(*n1.row, *n1.off, n1.x, q1, 0, b.x0, nx, m_tmp[0]);
        uint16 const amin = n1.row->min[n1.x];
        if (!n2.ok) {
          lmin = sgm_step(c, a, w, amin, m_p.p1, p2_between(x, y, n1.x, n1.y), l + 1, s);
        } else {
          LabelBox const& q2 = m_v.at(n2.x, n2.y);
          uint16 const* a2 = aligned(*n2.row, *n2.off, n2.x, q2, 0, b.x0, nx, m_tmp[1]);
          lmin = mgm_step(c, a, amin, p2_between(x, y, n1.x, n1.y), a2, n2.row->min[n2.x],
                          p2_between(x, y, n2.x, n2.y), w, m_p.p1, l + 1, s);
        }
      }
    } else {
      // 2-D labels: per dy row, the term of each neighbour from its rows dy - 1, dy, dy + 1.
      Nb const nbs[2] = {n1, n2};
      int const count = int(n1.ok) + int(n2.ok);
      for (int32 j = 0; j < b.ny; ++j) {
        int32 const dy = b.y0 + j;
        uint16* lj = l + int64(j) * (w + 2);
        std::fill(lj, lj + w + 2, kInf);
        std::fill(m_term.begin(), m_term.begin() + nx, uint16(0));
        for (int t = 0; t < count; ++t) {
          Nb const& n = nbs[t];
          LabelBox const& q = m_v.at(n.x, n.y);
          uint16 const* a = aligned(*n.row, *n.off, n.x, q, dy, b.x0, nx, m_tmp[0]);
          uint16 const* up = aligned(*n.row, *n.off, n.x, q, dy - 1, b.x0, nx, m_tmp[1]);
          uint16 const* down = aligned(*n.row, *n.off, n.x, q, dy + 1, b.x0, nx, m_tmp[2]);
          term_2d(a, up, down, nx, n.row->min[n.x], m_p.p1, p2_between(x, y, n.x, n.y), m_term.data());
        }
        uint8 const* cj = c + int64(j) * w;
        uint16* sj = s + int64(j) * w;
        for (int32 i = 0; i < nx; ++i) {
          uint16 const v = uint16(cj[i] + (count == 2 ? m_term[i] >> 1 : m_term[i]));
          lj[i + 1] = v;
          sj[i] = uint16(sj[i] + v);
          lmin = std::min(lmin, v);
        }
        for (int32 i = nx; i < w; ++i) sj[i] = uint16(sj[i] + kInf);  // phantoms, as in 1-D
      }
    }
    m_cur[k].min[x] = lmin;
  }

  RaggedVolume const& m_v;
  uint8 const* m_cost;
  ImageView<float> const& m_intensity;
  AggregateParams const& m_p;
  bool m_backward;
  uint16* m_sum;
  std::vector<Path> m_paths;
  RowCosts m_prev[4], m_cur[4];
  std::vector<uint16> m_inf, m_tmp[3], m_term;
  std::vector<int64> m_scratch_offsets;
  bool m_one_d = true;
};

void RunScan(RaggedVolume const& volume, uint8 const* cost, ImageView<float> const& intensity,
             AggregateParams const& params, bool backward, uint16* sum) {
  GroupScan(volume, cost, intensity, params, backward, sum).run();
}

}  // namespace vw::stereo::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <vw/Core/ThreadPool.h>

// The census cost loop wants the popcnt instruction, which the x86-64 baseline lacks.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define VW_POPCNT_CLONES __attribute__((target_clones("popcnt", "default")))
#else
#define VW_POPCNT_CLONES
#endif

namespace vw::stereo::detail {

HWY_EXPORT(RunScan);

void RaggedVolume::finish() {
  offset = ZeroedBuffer<int64>(box.size() + 1);
  int64 total = 0;
  for (std::size_t i = 0; i < box.size(); ++i) offset[i] = total, total += box[i].size();
  offset[box.size()] = total;
}

VW_POPCNT_CLONES void census_cost_run(uint64 code, uint64 const* right, int32 n, uint8* cost) {
  for (int32 i = 0; i < n; ++i) cost[i] = uint8(std::popcount(code ^ right[i]));
}

void aggregate_costs(RaggedVolume const& volume, uint8 const* cost, ImageView<float> const& intensity,
                     AggregateParams const& params, int threads, uint16* sum, uint16* scratch) {
  std::size_t const n = std::size_t(volume.labels());
  if (threads >= 2 && scratch) {
    parallel_for(
        2, [&](std::size_t g) { HWY_DYNAMIC_DISPATCH(RunScan)(volume, cost, intensity, params, g == 1, g == 0 ? sum : scratch); },
        2);
    std::size_t const chunk = std::size_t(1) << 20;
    parallel_for(
        (n + chunk - 1) / chunk,
        [&](std::size_t c) {
          for (std::size_t i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i) sum[i] = uint16(sum[i] + scratch[i]);
        },
        threads);
  } else {
    HWY_DYNAMIC_DISPATCH(RunScan)(volume, cost, intensity, params, false, sum);
    HWY_DYNAMIC_DISPATCH(RunScan)(volume, cost, intensity, params, true, sum);
  }
}

}  // namespace vw::stereo::detail
#endif  // HWY_ONCE
