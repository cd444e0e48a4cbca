#include <vw/Stereo/SemiGlobalMatcher.h>

#include <vw/Core/Thread.h>
#include <vw/Image/Algorithms.h>
#include <vw/Core/ThreadPool.h>
#include <vw/Core/detail/TargetClones.h>
#include <vw/Stereo/Census.h>
#include <vw/Stereo/detail/SemiGlobalAggregate.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>
#include <memory>
#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace vw::stereo {
namespace {

// The smallest of s[0, w) (w a multiple of kLabelQuantum; phantom labels hold sums above
// any real one), and the smallest outside [skip_lo, skip_hi] (0xFFFF if none).
VW_TARGET_CLONES uint16 min_label_cost(uint16 const* s, int32 w) {
  constexpr int32 Q = detail::kLabelQuantum;
  uint16 acc[Q];
  for (int32 k = 0; k < Q; ++k) acc[k] = s[k];
  for (int32 i0 = Q; i0 < w; i0 += Q)
    for (int32 k = 0; k < Q; ++k) acc[k] = std::min(acc[k], s[i0 + k]);
  uint16 m = acc[0];
  for (int32 k = 1; k < Q; ++k) m = std::min(m, acc[k]);
  return m;
}
VW_TARGET_CLONES uint16 min_label_cost_outside(uint16 const* s, int32 w, int32 skip_lo, int32 skip_hi) {
  constexpr int32 Q = detail::kLabelQuantum;
  // Skipped lanes read as 0xFFFF: index - skip_lo, unsigned, is at most skip_hi - skip_lo
  // exactly for them (all in uint16, so that the loop vectorizes).
  uint16 const lo = uint16(skip_lo), span = uint16(skip_hi - skip_lo);
  uint16 acc[Q];
  for (int32 k = 0; k < Q; ++k) acc[k] = 0xFFFF;
  for (int32 i0 = 0; i0 < w; i0 += Q)
    for (int32 k = 0; k < Q; ++k) {
      uint16 const rel = uint16(uint16(i0 + k) - lo);
      uint16 const hide = rel <= span ? uint16(0xFFFF) : uint16(0);
      acc[k] = std::min(acc[k], uint16(s[i0 + k] | hide));
    }
  uint16 m = acc[0];
  for (int32 k = 1; k < Q; ++k) m = std::min(m, acc[k]);
  return m;
}
// One left pixel's labels against the right pixels they land on (consecutive): each right
// pixel keeps the smallest cost and its label (the first on a tie).
VW_TARGET_CLONES void right_winners(uint16 const* s, int32 n, uint16* best, int32* back, int32 label0) {
  for (int32 i = 0; i < n; ++i) {
    bool const better = s[i] < best[i];
    best[i] = better ? s[i] : best[i];
    back[i] = better ? label0 + i : back[i];
  }
}

using detail::LabelBox;
using detail::RaggedVolume;
using Disparity = ImageView<PixelMask<Vector2f>>;

int thread_count(SemiGlobalOptions const& o) { return o.threads > 0 ? o.threads : Thread::default_num_threads(); }

/// One level's result: the checked disparity, and per pixel the integer disparity the next
/// finer level centres its search on (the checked one where valid, else the raw winner).
struct LevelResult {
  Disparity disparity;
  detail::ZeroedBuffer<Vector2i> guide;
};

// ---- Pyramid ---------------------------------------------------------------------------

ImageView<float> half(ImageView<float> const& im) {
  int32 const c = (im.cols() + 1) / 2, r = (im.rows() + 1) / 2;
  ImageView<float> out(c, r);
  for (int32 y = 0; y < r; ++y) {
    int32 const y0 = 2 * y, y1 = std::min(2 * y + 1, im.rows() - 1);
    for (int32 x = 0; x < c; ++x) {
      int32 const x0 = 2 * x, x1 = std::min(2 * x + 1, im.cols() - 1);
      out(x, y) = 0.25f * ((im(x0, y0) + im(x1, y0)) + (im(x0, y1) + im(x1, y1)));
    }
  }
  return out;
}

ImageView<uint8> half_mask(ImageView<uint8> const& m) {  // valid only where all four are
  int32 const c = (m.cols() + 1) / 2, r = (m.rows() + 1) / 2;
  ImageView<uint8> out(c, r);
  for (int32 y = 0; y < r; ++y) {
    int32 const y0 = 2 * y, y1 = std::min(2 * y + 1, m.rows() - 1);
    for (int32 x = 0; x < c; ++x) {
      int32 const x0 = 2 * x, x1 = std::min(2 * x + 1, m.cols() - 1);
      out(x, y) = uint8(m(x0, y0) && m(x1, y0) && m(x0, y1) && m(x1, y1));
    }
  }
  return out;
}

// The image grown by (px, py) masked pixels before its first column and row.
void pad_front(ImageView<float>& im, ImageView<uint8>& mask, int32 px, int32 py) {
  if (mask.cols() == 0) {
    mask.set_size(im.cols(), im.rows());
    for (uint8& v : mask) v = 1;
  }
  if (px == 0 && py == 0) return;
  ImageView<float> g(im.cols() + px, im.rows() + py);
  ImageView<uint8> gm(im.cols() + px, im.rows() + py);
  for (int32 y = 0; y < im.rows(); ++y)
    for (int32 x = 0; x < im.cols(); ++x) g(x + px, y + py) = im(x, y), gm(x + px, y + py) = mask(x, y);
  im = g;
  mask = gm;
}

int32 floor_half(int32 v) { return v >= 0 ? v / 2 : -((-v + 1) / 2); }
int32 ceil_half(int32 v) { return -floor_half(-v); }

// ---- Matching one level ----------------------------------------------------------------

class LevelMatcher {
public:
  LevelMatcher(ImageView<float> const& left, ImageView<float> const& right, ImageView<uint8> const& lmask,
               ImageView<uint8> const& rmask, Vector2i origin, BBox2i search, SemiGlobalOptions const& o,
               SemiGlobalStats* stats, bool coarse)
      : m_left(left), m_right(right), m_lmask(lmask), m_rmask(rmask), m_origin(origin), m_search(search), m_o(o),
        m_stats(stats), m_threads(thread_count(o)), m_coarse(coarse) {}

  LevelResult run(RaggedVolume const& volume) {
    check_memory(volume);
    { census(); }
    int64 const n = volume.labels();
    detail::ZeroedBuffer<uint8> cost(static_cast<std::size_t>(n));
    costs(volume, cost.data());
    detail::ZeroedBuffer<uint16> sum(static_cast<std::size_t>(n)), scratch(m_threads >= 2 ? std::size_t(n) : 0);
    detail::AggregateParams p;
    p.paths = m_coarse ? 4 : m_o.paths;  // a coarser level only guides the ranges
    p.mgm = m_o.mgm;
    p.p1 = uint16(m_o.p1);
    p.p2 = uint16(m_o.p2);
    p.p2_gradient_scale = m_o.p2_gradient_scale;
    ImageView<float> intensity;
    if (m_o.p2_gradient_scale > 0) intensity = normalized(m_left);
    detail::aggregate_costs(volume, cost.data(), intensity, p, m_threads, sum.data(), scratch.empty() ? nullptr : scratch.data());
    scratch.reset();
    cost.reset();
    return select(volume, sum.data());
  }

private:
  void check_memory(RaggedVolume const& v) {
    int64 const pixels = int64(v.cols) * v.rows;
    int64 const per_label = 3 + (m_threads >= 2 ? 2 : 0);  // costs, sums (and the second group's)
    int64 const bytes = v.labels() * per_label + pixels * int64(sizeof(LabelBox) + 8 + 16 + 16) +
                        int64(m_right.cols()) * m_right.rows() * 8;
    if (m_stats) m_stats->peak_bytes = std::max(m_stats->peak_bytes, bytes);
    double const mb = double(bytes) / (1024.0 * 1024.0);
    if (mb > m_o.max_memory_mb) {
      std::ostringstream msg;
      msg.precision(1);
      msg << std::fixed << "semi_global_matching: the cost volume of " << v.cols << "x" << v.rows << " pixels ("
          << v.labels() << " disparity labels) needs " << mb << " MB, more than SemiGlobalOptions::max_memory_mb = "
          << m_o.max_memory_mb << "; raise max_memory_mb, or match in blocks with semi_global_view "
          << "(block_size), or narrow the search range";
      vw_throw(ArgumentErr() << msg.str());
    }
  }

  static ImageView<float> normalized(ImageView<float> const& im) {
    float lo = std::numeric_limits<float>::max(), hi = -lo;
    for (float v : im) lo = std::min(lo, v), hi = std::max(hi, v);
    float const scale = hi > lo ? 1.0f / (hi - lo) : 1.0f;
    ImageView<float> out(im.cols(), im.rows());
    for (int32 y = 0; y < im.rows(); ++y)
      for (int32 x = 0; x < im.cols(); ++x) out(x, y) = (im(x, y) - lo) * scale;
    return out;
  }

  void census() {
    auto code = [&](ImageView<float> const& im) {
      return m_o.ternary_census ? ternary_census_transform(im, m_o.census_window, m_o.ternary_epsilon)
                                : census_transform(im, m_o.census_window);
    };
    parallel_for(2, [&](std::size_t i) { (i == 0 ? m_lc : m_rc) = code(i == 0 ? m_left : m_right); }, m_threads);
    int32 const bits = (m_o.census_window.x() * m_o.census_window.y() - 1) * (m_o.ternary_census ? 2 : 1);
    m_outside = uint8(bits / 2);
  }

  // The census distance of every label; labels whose right pixel is outside the right image
  // or masked get the neutral cost of half the code's bits.
  void costs(RaggedVolume const& v, uint8* cost) const {
    int32 const rc = m_right.cols(), rr = m_right.rows();
    bool const rmask = m_rmask.cols() != 0;
    parallel_for(
        std::size_t(v.rows),
        [&](std::size_t yi) {
          int32 const y = int32(yi);
          for (int32 x = 0; x < v.cols; ++x) {
            LabelBox const& b = v.at(x, y);
            uint8* c = cost + v.start(x, y);
            uint64 const code = m_lc(x, y);
            int32 const w = b.stride();
            for (int32 j = 0; j < b.ny; ++j, c += w) {
              std::fill(c + b.nx, c + w, detail::kPhantomCost);
              int32 const yr = y + b.y0 + j - m_origin.y();
              if (yr < 0 || yr >= rr) {
                std::fill(c, c + b.nx, m_outside);
                continue;
              }
              int32 const xr0 = x + b.x0 - m_origin.x();  // right column of label 0
              int32 const lo = std::clamp(-xr0, 0, b.nx), hi = std::clamp(rc - xr0, lo, b.nx);
              std::fill(c, c + lo, m_outside);
              std::fill(c + hi, c + b.nx, m_outside);
              if (hi > lo) detail::census_cost_run(code, &m_rc(xr0 + lo, yr), hi - lo, c + lo);
              if (rmask)
                for (int32 i = lo; i < hi; ++i)
                  if (!m_rmask(xr0 + i, yr)) c[i] = m_outside;
            }
          }
        },
        m_threads);
  }

  // Winner-take-all, uniqueness, sub-pixel fit, left/right check, then the filters.
  LevelResult select(RaggedVolume const& v, uint16 const* sum) const {
    int32 const cols = v.cols, rows = v.rows;
    LevelResult res;
    res.disparity.set_size(cols, rows);
    res.guide = detail::ZeroedBuffer<Vector2i>(std::size_t(cols) * rows);
    bool const one_d = m_search.height() == 0;
    { parallel_for(
        std::size_t(rows),
        [&](std::size_t yi) {
          int32 const y = int32(yi);
          for (int32 x = 0; x < cols; ++x) winner(v, sum, x, y, res);
        },
        m_threads); }
    { if (m_o.lr_threshold >= 0) lr_check(v, sum, one_d, res); }
    if (m_lmask.cols() != 0)  // before the filters, so masked pixels give them nothing
      for (int32 y = 0; y < rows; ++y)
        for (int32 x = 0; x < cols; ++x)
          if (!m_lmask(x, y)) res.disparity(x, y).invalidate();
    { if (m_o.median) res.disparity = median3(res.disparity, one_d); }
    // A coarser level only guides the finer ranges, which the speckles barely widen.
    { if (m_o.speckle_size > 0 && !m_coarse) speckle(res.disparity); }
    // The masks, last, on the final values: a masked left pixel, or a match that (rounded)
    // lands on a masked right pixel, is invalid.
    if (m_lmask.cols() != 0 || m_rmask.cols() != 0)
      for (int32 y = 0; y < rows; ++y)
        for (int32 x = 0; x < cols; ++x) {
          PixelMask<Vector2f>& d = res.disparity(x, y);
          if (!d.valid()) continue;
          int32 const xr = x + int32(std::lround(d.child().x())) - m_origin.x();
          int32 const yr = y + int32(std::lround(d.child().y())) - m_origin.y();
          bool const inside = xr >= 0 && yr >= 0 && xr < m_right.cols() && yr < m_right.rows();
          if ((m_lmask.cols() != 0 && !m_lmask(x, y)) || (m_rmask.cols() != 0 && (!inside || !m_rmask(xr, yr))))
            d.invalidate();
        }
    parallel_for(
        std::size_t(rows),
        [&](std::size_t y) {
          for (int32 x = 0; x < cols; ++x) {
            PixelMask<Vector2f> const& d = res.disparity(x, int32(y));
            if (d.valid())
              res.guide[y * cols + x] = Vector2i(int32(std::lround(d.child().x())), int32(std::lround(d.child().y())));
          }
        },
        m_threads);
    return res;
  }

  void winner(RaggedVolume const& v, uint16 const* sum, int32 x, int32 y, LevelResult& res) const {
    LabelBox const& b = v.at(x, y);
    uint16 const* s = sum + v.start(x, y);
    int32 const w = b.stride();
    int32 bi = 0, bj = 0;
    uint16 bc;
    uint32 second = std::numeric_limits<uint32>::max();
    if (b.ny == 1) {
      bc = min_label_cost(s, w);
      while (s[bi] != bc) ++bi;
      uint16 const other = min_label_cost_outside(s, w, bi - 1, bi + 1);
      if (other != 0xFFFF && other < detail::kPhantomSum) second = other;
    } else {
      bc = s[0];
      for (int32 j = 0; j < b.ny; ++j)
        for (int32 i = 0; i < b.nx; ++i)
          if (s[int64(j) * w + i] < bc) bc = s[int64(j) * w + i], bi = i, bj = j;
      for (int32 j = 0; j < b.ny; ++j) {
        uint16 const* sj = s + int64(j) * w;
        if (std::abs(j - bj) > 1) {
          for (int32 i = 0; i < b.nx; ++i) second = std::min<uint32>(second, sj[i]);
        } else {
          for (int32 i = 0; i < bi - 1; ++i) second = std::min<uint32>(second, sj[i]);
          for (int32 i = bi + 2; i < b.nx; ++i) second = std::min<uint32>(second, sj[i]);
        }
      }
    }
    res.guide[std::size_t(y) * v.cols + x] = Vector2i(b.x0 + bi, b.y0 + bj);
    PixelMask<Vector2f> out;
    if (second == std::numeric_limits<uint32>::max() || float(bc) <= (1.0f - m_o.uniqueness) * float(second)) {
      int64 const best = int64(bj) * w + bi;
      auto fit = [&](int32 at, int32 count, int64 stride) -> float {
        if (m_o.subpixel == SemiGlobalSubpixel::none || at == 0 || at == count - 1) return 0.0f;
        float const cm = s[best - stride], c0 = s[best], cp = s[best + stride];
        if (m_o.subpixel == SemiGlobalSubpixel::parabola) {
          float const den = cm - 2 * c0 + cp;
          return den > 0 ? std::clamp((cm - cp) / (2 * den), -0.5f, 0.5f) : 0.0f;
        }
        float const den = cp < cm ? cm - c0 : cp - c0;  // equiangular: the steeper side's slope
        return den > 0 ? std::clamp(0.5f * (cm - cp) / den, -0.5f, 0.5f) : 0.0f;
      };
      out = PixelMask<Vector2f>(Vector2f(float(b.x0 + bi) + fit(bi, b.nx, 1), float(b.y0 + bj) + fit(bj, b.ny, w)));
    }
    res.disparity(x, y) = out;
  }

  // The right image's winner among the left pixels that can match each right pixel, from
  // the same summed costs; a left match survives if that winner points back within the
  // threshold (in whole pixels).
  void lr_check(RaggedVolume const& v, uint16 const* sum, bool one_d, LevelResult& res) const {
    int32 const rc = m_right.cols(), rr = m_right.rows();
    detail::ZeroedBuffer<uint16> best(std::size_t(rc) * rr);
    std::fill(best.begin(), best.end(), std::numeric_limits<uint16>::max());
    detail::ZeroedBuffer<int32> back_x(std::size_t(rc) * rr), back_y(one_d ? 0 : std::size_t(rc) * rr);
    auto scan_row = [&](int32 y) {
      for (int32 x = 0; x < v.cols; ++x) {
        LabelBox const& b = v.at(x, y);
        uint16 const* s = sum + v.start(x, y);
        for (int32 j = 0; j < b.ny; ++j) {
          int32 const yr = y + b.y0 + j - m_origin.y();
          if (yr < 0 || yr >= rr) continue;
          int32 const xr0 = x + b.x0 - m_origin.x();
          int32 const lo = std::clamp(-xr0, 0, b.nx), hi = std::clamp(rc - xr0, lo, b.nx);
          if (hi == lo) continue;
          std::size_t const k = std::size_t(yr) * rc + (xr0 + lo);
          if (one_d) {
            right_winners(s + int64(j) * b.stride() + lo, hi - lo, &best[k], &back_x[k], b.x0 + lo);
          } else {
            for (int32 i = lo; i < hi; ++i) {
              uint16 const c = s[int64(j) * b.stride() + i];
              if (c < best[k + (i - lo)]) best[k + (i - lo)] = c, back_x[k + (i - lo)] = b.x0 + i, back_y[k + (i - lo)] = b.y0 + j;
            }
          }
        }
      }
    };
    if (one_d && m_origin.y() == 0 && rr == v.rows)  // each row meets only its own right row
      parallel_for(std::size_t(v.rows), [&](std::size_t y) { scan_row(int32(y)); }, m_threads);
    else
      for (int32 y = 0; y < v.rows; ++y) scan_row(y);
    parallel_for(std::size_t(v.rows), [&](std::size_t yi) {
      int32 const y = int32(yi);
      for (int32 x = 0; x < v.cols; ++x) {
        PixelMask<Vector2f>& d = res.disparity(x, y);
        if (!d.valid()) continue;
        Vector2i const w = res.guide[std::size_t(y) * v.cols + x];
        int32 const xr = x + w.x() - m_origin.x(), yr = y + w.y() - m_origin.y();
        bool keep = xr >= 0 && yr >= 0 && xr < rc && yr < rr;
        if (keep) {
          std::size_t const k = std::size_t(yr) * rc + xr;
          int32 const by = one_d ? m_search.min().y() : back_y[k];
          keep = std::abs(back_x[k] - w.x()) <= m_o.lr_threshold && std::abs(by - w.y()) <= m_o.lr_threshold &&
                 (m_rmask.cols() == 0 || m_rmask(xr, yr));
        }
        if (!keep) d.invalidate();
      }
    }, m_threads);
  }

  // The median of each valid pixel's valid 3x3 neighbours, per component (dy only for a
  // 2-D search).
  Disparity median3(Disparity const& d, bool one_d) const {
    int32 const cols = d.cols(), rows = d.rows();
    Disparity out(cols, rows);
    parallel_for(
        std::size_t(rows),
        [&](std::size_t yi) {
          int32 const y = int32(yi);
          int32 const j0 = std::max(0, y - 1), j1 = std::min(rows - 1, y + 1);
          for (int32 x = 0; x < cols; ++x) {
            if (!d(x, y).valid()) continue;
            float xs[9], ys[9];
            int n = 0;
            for (int32 j = j0; j <= j1; ++j)
              for (int32 i = std::max(0, x - 1); i <= std::min(cols - 1, x + 1); ++i) {
                PixelMask<Vector2f> const& q = d(i, j);
                if (q.valid()) xs[n] = q.child().x(), ys[n] = q.child().y(), ++n;
              }
            out(x, y) = PixelMask<Vector2f>(Vector2f(middle(xs, n), one_d ? d(x, y).child().y() : middle(ys, n)));
          }
        },
        m_threads);
    return out;
  }

  // The median of nine by a 19-exchange network (min/max, no branches).
  static float median9(float const* in) {
    float p[9];
    for (int i = 0; i < 9; ++i) p[i] = in[i];
    auto sort2 = [&](int a, int b) {
      float const lo = std::min(p[a], p[b]), hi = std::max(p[a], p[b]);
      p[a] = lo, p[b] = hi;
    };
    sort2(1, 2), sort2(4, 5), sort2(7, 8), sort2(0, 1), sort2(3, 4), sort2(6, 7), sort2(1, 2), sort2(4, 5), sort2(7, 8);
    p[3] = std::max(p[0], p[3]), p[5] = std::min(p[5], p[8]);
    sort2(4, 7);
    p[6] = std::max(p[3], p[6]), p[4] = std::max(p[1], p[4]), p[2] = std::min(p[2], p[5]), p[4] = std::min(p[4], p[7]);
    sort2(4, 2);
    p[4] = std::max(p[6], p[4]);
    return std::min(p[4], p[2]);
  }

  // The element of rank n / 2 (ties ranked by position), without branches on the data: a
  // sort's swaps through memory cost this loop most of its time.
  static float middle(float const* v, int n) {
    if (n == 9) return median9(v);
    float out = v[0];
    for (int i = 0; i < n; ++i) {
      int rank = 0;
      for (int j = 0; j < n; ++j) rank += int(v[j] < v[i]) + int(j < i && v[j] == v[i]);
      out = rank == n / 2 ? v[i] : out;
    }
    return out;
  }

  // Invalidates the 4-connected regions (neighbours within speckle_range in both
  // components) of fewer than speckle_size pixels.
  void speckle(Disparity& d) const {
    int32 const cols = d.cols(), rows = d.rows();
    std::size_t const n = std::size_t(cols) * rows;
    detail::ZeroedBuffer<float> dx(n), dy(n);
    detail::ZeroedBuffer<uint8> state(n);  // 0 invalid, 1 valid and unvisited, 2 visited
    for (int32 y = 0; y < rows; ++y)
      for (int32 x = 0; x < cols; ++x) {
        std::size_t const k = std::size_t(y) * cols + x;
        PixelMask<Vector2f> const& p = d(x, y);
        state[k] = p.valid() ? 1 : 0;
        dx[k] = p.child().x(), dy[k] = p.child().y();
      }
    float const r = m_o.speckle_range;
    std::vector<int64> stack, members;
    for (std::size_t start = 0; start < n; ++start) {
      if (state[start] != 1) continue;
      members.clear();
      stack.assign(1, int64(start));
      state[start] = 2;
      while (!stack.empty()) {
        int64 const p = stack.back();
        stack.pop_back();
        members.push_back(p);
        int32 const x = int32(p % cols), y = int32(p / cols);
        auto visit = [&](bool inside, int64 q) {
          if (inside && state[q] == 1 && std::abs(dx[q] - dx[p]) <= r && std::abs(dy[q] - dy[p]) <= r)
            state[q] = 2, stack.push_back(q);
        };
        visit(x > 0, p - 1);
        visit(x + 1 < cols, p + 1);
        visit(y > 0, p - cols);
        visit(y + 1 < rows, p + cols);
      }
      if (int64(members.size()) < m_o.speckle_size)
        for (int64 p : members) d(int32(p % cols), int32(p / cols)).invalidate();
    }
  }

  ImageView<float> const& m_left;
  ImageView<float> const& m_right;
  ImageView<uint8> const& m_lmask;
  ImageView<uint8> const& m_rmask;
  Vector2i m_origin;
  BBox2i m_search;
  SemiGlobalOptions const& m_o;
  SemiGlobalStats* m_stats;
  int m_threads;
  bool m_coarse;
  ImageView<uint64> m_lc, m_rc;
  uint8 m_outside = 0;
};

// The label boxes of a fine level from the coarser level's guide: per pixel the min..max of
// the doubled guide over the 3x3 coarse pixels around it, ± margin, within the search.
RaggedVolume ranges_from_coarse(int32 cols, int32 rows, LevelResult const& coarse, int32 ccols, int32 crows,
                                BBox2i search, int32 margin, int threads) {
  detail::ZeroedBuffer<Vector2i> lo(coarse.guide.size()), hi(coarse.guide.size());
  parallel_for(std::size_t(crows), [&](std::size_t yi) {
    int32 const y = int32(yi);
    for (int32 x = 0; x < ccols; ++x) {
      Vector2i a(std::numeric_limits<int32>::max(), std::numeric_limits<int32>::max()), b(-a.x(), -a.y());
      for (int32 j = std::max(0, y - 1); j <= std::min(crows - 1, y + 1); ++j)
        for (int32 i = std::max(0, x - 1); i <= std::min(ccols - 1, x + 1); ++i) {
          Vector2i const g = coarse.guide[std::size_t(j) * ccols + i];
          a = Vector2i(std::min(a.x(), g.x()), std::min(a.y(), g.y()));
          b = Vector2i(std::max(b.x(), g.x()), std::max(b.y(), g.y()));
        }
      lo[std::size_t(y) * ccols + x] = a;
      hi[std::size_t(y) * ccols + x] = b;
    }
  }, threads);
  RaggedVolume v;
  v.cols = cols;
  v.rows = rows;
  v.box = detail::ZeroedBuffer<LabelBox>(std::size_t(cols) * rows);
  int32 const sx0 = search.min().x(), sx1 = search.max().x(), sy0 = search.min().y(), sy1 = search.max().y();
  bool const one_d = sy0 == sy1;
  parallel_for(std::size_t(rows), [&](std::size_t yi) {
    int32 const y = int32(yi);
    for (int32 x = 0; x < cols; ++x) {
      std::size_t const k = std::size_t(std::min(y / 2, crows - 1)) * ccols + std::min(x / 2, ccols - 1);
      int32 const x0 = std::clamp(2 * lo[k].x() - margin, sx0, sx1), x1 = std::clamp(2 * hi[k].x() + margin, x0, sx1);
      int32 const y0 = one_d ? sy0 : std::clamp(2 * lo[k].y() - margin, sy0, sy1);
      int32 const y1 = one_d ? sy0 : std::clamp(2 * hi[k].y() + margin, y0, sy1);
      v.box[std::size_t(y) * cols + x] = LabelBox{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
    }
  }, threads);
  v.finish();
  return v;
}

LevelResult match_level(ImageView<float> left, ImageView<float> right, ImageView<uint8> lmask, ImageView<uint8> rmask,
                        Vector2i origin, BBox2i search, int levels, SemiGlobalOptions const& o, SemiGlobalStats* stats,
                        bool coarse = false) {
  RaggedVolume v;
  if (levels == 0) {
    v.cols = left.cols();
    v.rows = left.rows();
    v.box = detail::ZeroedBuffer<LabelBox>(std::size_t(v.cols) * v.rows);
    for (LabelBox& b : v.box) b = LabelBox{search.min().x(), search.min().y(), search.width() + 1, search.height() + 1};
    v.finish();
  } else {
    // Make the right image's origin even, so that both halve onto one grid.
    int32 const px = origin.x() & 1, py = origin.y() & 1;
    ImageView<float> r = right;
    ImageView<uint8> rm = rmask;
    if (px || py || rm.cols() != 0) {
      r = copy(right);
      pad_front(r, rm, px, py);
    }
    Vector2i const corigin((origin.x() - px) / 2, (origin.y() - py) / 2);
    BBox2i const csearch(floor_half(search.min().x()), floor_half(search.min().y()),
                         ceil_half(search.max().x()) - floor_half(search.min().x()),
                         ceil_half(search.max().y()) - floor_half(search.min().y()));
    ImageView<float> const cl = half(left);
    LevelResult const coarse = match_level(cl, half(r), lmask.cols() ? half_mask(lmask) : ImageView<uint8>(),
                                           rm.cols() ? half_mask(rm) : ImageView<uint8>(), corigin, csearch,
                                           levels - 1, o, stats, true);
    v = ranges_from_coarse(left.cols(), left.rows(), coarse, cl.cols(), cl.rows(), search, o.range_margin,
                           thread_count(o));
    if (stats) stats->levels = levels;
  }
  SemiGlobalStats level_stats;
  LevelResult res = LevelMatcher(left, right, lmask, rmask, origin, search, o, &level_stats, coarse).run(v);
  if (stats) {
    if (!coarse) stats->labels = v.labels();
    stats->peak_bytes = std::max(stats->peak_bytes, level_stats.peak_bytes);
  }
  return res;
}

int auto_levels(BBox2i search, int32 cols, int32 rows) {
  int32 const range = std::max(search.width(), search.height()) + 1;
  int levels = 0;
  while ((range >> levels) > 48 && (std::min(cols, rows) >> (levels + 1)) >= 32) ++levels;
  return levels;
}

void check_inputs(char const* what, ImageView<float> const& left, ImageView<float> const& right,
                  ImageView<uint8> const& lmask, ImageView<uint8> const& rmask, BBox2i search) {
  if (left.cols() != right.cols() || left.rows() != right.rows())
    vw_throw(ArgumentErr() << what << ": the images differ in size (" << left.cols() << "x" << left.rows() << " and "
                           << right.cols() << "x" << right.rows() << ")");
  if (lmask.cols() != 0 && (lmask.cols() != left.cols() || lmask.rows() != left.rows()))
    vw_throw(ArgumentErr() << what << ": the left mask is not the size of the left image");
  if (rmask.cols() != 0 && (rmask.cols() != right.cols() || rmask.rows() != right.rows()))
    vw_throw(ArgumentErr() << what << ": the right mask is not the size of the right image");
  if (search.width() < 0 || search.height() < 0)
    vw_throw(ArgumentErr() << what << ": empty search range (" << search.width() << "x" << search.height() << ")");
}

}  // namespace

void check_semi_global_options(char const* what, SemiGlobalOptions const& o) {
  if (o.paths != 8 && o.paths != 4) vw_throw(ArgumentErr() << what << ": paths must be 8 or 4 (got " << o.paths << ")");
  int32 const bits = (o.census_window.x() * o.census_window.y() - 1) * (o.ternary_census ? 2 : 1);
  if (o.p1 < 0 || o.p2 < o.p1 || o.p2 + bits >= detail::kMaxPathCost)
    vw_throw(ArgumentErr() << what << ": need 0 <= p1 <= p2 and p2 + census bits < " << detail::kMaxPathCost << " (got p1 "
                           << o.p1 << ", p2 " << o.p2 << ")");
  if (!(o.uniqueness >= 0 && o.uniqueness < 1))
    vw_throw(ArgumentErr() << what << ": uniqueness must be in [0, 1) (got " << o.uniqueness << ")");
  if (!(o.p2_gradient_scale >= 0)) vw_throw(ArgumentErr() << what << ": p2_gradient_scale must be >= 0");
  if (o.range_margin < 1) vw_throw(ArgumentErr() << what << ": range_margin must be at least 1");
  if (o.pyramid_levels < -1 || o.pyramid_levels > 12)
    vw_throw(ArgumentErr() << what << ": pyramid_levels must be -1 (automatic) or 0..12");
  if (o.block_size < 16 || o.block_margin < 0)
    vw_throw(ArgumentErr() << what << ": block_size must be at least 16 and block_margin at least 0");
  if (!(o.max_memory_mb > 0)) vw_throw(ArgumentErr() << what << ": max_memory_mb must be positive");
  if (o.speckle_size < 0) vw_throw(ArgumentErr() << what << ": speckle_size must be >= 0");
  // The census window, checked by the transforms themselves on a one-pixel image.
  (void)(o.ternary_census ? ternary_census_transform(ImageView<float>(1, 1), o.census_window, o.ternary_epsilon)
                          : census_transform(ImageView<float>(1, 1), o.census_window));
}

namespace detail {
ImageView<PixelMask<Vector2f>> semi_global_core(ImageView<float> const& left, ImageView<float> const& right,
                                                ImageView<uint8> const& left_mask,
                                                ImageView<uint8> const& right_mask, Vector2i right_origin,
                                                BBox2i search, SemiGlobalOptions const& options,
                                                SemiGlobalStats* stats) {
  if (left.cols() == 0 || left.rows() == 0) return ImageView<PixelMask<Vector2f>>(left.cols(), left.rows());
  int const levels = options.pyramid_levels >= 0 ? options.pyramid_levels : auto_levels(search, left.cols(), left.rows());
  SemiGlobalStats local;
  LevelResult res = match_level(left, right, left_mask, right_mask, right_origin, search, levels, options,
                                stats ? stats : &local);
  return res.disparity;
}
}  // namespace detail

ImageView<PixelMask<Vector2f>> semi_global_matching(ImageView<float> const& left, ImageView<float> const& right,
                                                    ImageView<uint8> const& left_mask,
                                                    ImageView<uint8> const& right_mask, BBox2i search,
                                                    SemiGlobalOptions const& options, SemiGlobalStats* stats) {
  check_semi_global_options("semi_global_matching", options);
  check_inputs("semi_global_matching", left, right, left_mask, right_mask, search);
  return detail::semi_global_core(left, right, left_mask, right_mask, Vector2i(0, 0), search, options, stats);
}

ImageView<PixelMask<Vector2f>> semi_global_matching(ImageView<float> const& left, ImageView<float> const& right,
                                                    BBox2i search, SemiGlobalOptions const& options,
                                                    SemiGlobalStats* stats) {
  return semi_global_matching(left, right, ImageView<uint8>(), ImageView<uint8>(), search, options, stats);
}

}  // namespace vw::stereo
