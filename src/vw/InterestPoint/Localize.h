// Peak finding and quadratic localization on interest images, shared by the detectors.
// Internals (namespace detail), installed because the public templates use them.
#ifndef VW_INTERESTPOINT_LOCALIZE_H
#define VW_INTERESTPOINT_LOCALIZE_H

#include <vw/Image/ImageView.h>
#include <vw/InterestPoint/Interest.h>

#include <cmath>
#include <cstddef>
#include <vector>

namespace vw::ip::detail {

/// Whether v, compared with its neighbours by `beats` (strictly greater or strictly less),
/// wins against the 3x3 neighbourhood at `p` in a row-major image of stride `s`; the centre
/// itself is skipped when `skip_centre`.
template <class T, class Cmp> inline bool beats_3x3(T v, T const* p, std::ptrdiff_t s, bool skip_centre, Cmp beats) {
  for (std::ptrdiff_t dy = -1; dy <= 1; ++dy)
    for (std::ptrdiff_t dx = -1; dx <= 1; ++dx) {
      if (skip_centre && dx == 0 && dy == 0) continue;
      if (!beats(v, p[dy * s + dx])) return false;
    }
  return true;
}

/// +1 for a maximum, -1 for a minimum, 0 otherwise, of the pixel at `p` against its
/// neighbours in its own plane and (when not null) the planes below and above.
template <class T>
inline int peak_kind(T const* p, T const* below, T const* above, std::ptrdiff_t s, PeakType type) {
  T const v = *p;
  // Most pixels fail against their left and right neighbours already: test those first.
  bool const may_max = type != IP_MIN && v > p[-1] && v > p[1];
  bool const may_min = type != IP_MAX && v < p[-1] && v < p[1];
  if (!may_max && !may_min) return 0;
  auto const gt = [](T a, T b) { return a > b; };
  auto const lt = [](T a, T b) { return a < b; };
  if (may_max && beats_3x3(v, p, s, true, gt) && (!below || beats_3x3(v, below, s, false, gt)) &&
      (!above || beats_3x3(v, above, s, false, gt)))
    return 1;
  if (may_min && beats_3x3(v, p, s, true, lt) && (!below || beats_3x3(v, below, s, false, lt)) &&
      (!above || beats_3x3(v, above, s, false, lt)))
    return -1;
  return 0;
}

/// Solves the n x n system h x = -g (n = 2 or 3) by Cramer's rule; false when singular.
inline bool solve_newton(int n, double const h[3][3], double const g[3], double x[3]) {
  auto det3 = [](double const m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  if (n == 2) {
    double const d = h[0][0] * h[1][1] - h[0][1] * h[1][0];
    if (!(std::abs(d) > 1e-20)) return false;
    x[0] = -(g[0] * h[1][1] - g[1] * h[0][1]) / d;
    x[1] = -(h[0][0] * g[1] - h[1][0] * g[0]) / d;
    x[2] = 0;
    return true;
  }
  double const d = det3(h);
  if (!(std::abs(d) > 1e-20)) return false;
  for (int c = 0; c < 3; ++c) {
    double m[3][3];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) m[r][k] = k == c ? -g[r] : h[r][k];
    x[c] = det3(m) / d;
  }
  return true;
}

/// A peak refined to sub-pixel (and sub-plane) precision: offsets from the integer sample
/// and the interpolated value.
struct RefinedPeak {
  int32 x, y, k;
  double dx, dy, dk, value;
  double trace, det;  ///< of the 2x2 spatial Hessian: an edge has one curvature much larger

  /// True when the ratio of the principal curvatures is below r (Lowe's test against points
  /// on edges and ridges, whose position along the edge is ill-defined).
  bool is_blob_like(double r) const { return det > 0 && trace * trace * r < (r + 1) * (r + 1) * det; }
};

/// Fits a quadratic to the samples around (x, y) of planes[k] (and, with more than one
/// plane, planes k - 1 and k + 1) and moves to the neighbouring sample while an offset
/// exceeds half a sample, at most 5 times. False when the fit is singular, leaves pixels
/// [1, size - 2] or planes [kmin, kmax], or does not settle.
template <class T>
bool refine_peak(std::vector<ImageView<T> const*> const& planes, int32 x, int32 y, int32 k, int32 kmin, int32 kmax,
                 RefinedPeak& out) {
  bool const scaled = planes.size() > 1;
  int32 const cols = planes[0]->cols(), rows = planes[0]->rows();
  for (int iter = 0; iter < 5; ++iter) {
    ImageView<T> const& c = *planes[std::size_t(k)];
    auto at = [&](int32 dk, int32 dx, int32 dy) { return double((*planes[std::size_t(k + dk)])(x + dx, y + dy)); };
    double const v = c(x, y);
    double g[3], h[3][3], off[3];
    g[0] = 0.5 * (at(0, 1, 0) - at(0, -1, 0));
    g[1] = 0.5 * (at(0, 0, 1) - at(0, 0, -1));
    h[0][0] = at(0, 1, 0) - 2 * v + at(0, -1, 0);
    h[1][1] = at(0, 0, 1) - 2 * v + at(0, 0, -1);
    h[0][1] = h[1][0] = 0.25 * (at(0, 1, 1) - at(0, -1, 1) - at(0, 1, -1) + at(0, -1, -1));
    g[2] = 0;
    h[0][2] = h[1][2] = h[2][0] = h[2][1] = h[2][2] = 0;
    if (scaled) {
      g[2] = 0.5 * (at(1, 0, 0) - at(-1, 0, 0));
      h[2][2] = at(1, 0, 0) - 2 * v + at(-1, 0, 0);
      h[0][2] = h[2][0] = 0.25 * (at(1, 1, 0) - at(1, -1, 0) - at(-1, 1, 0) + at(-1, -1, 0));
      h[1][2] = h[2][1] = 0.25 * (at(1, 0, 1) - at(1, 0, -1) - at(-1, 0, 1) + at(-1, 0, -1));
    }
    if (!solve_newton(scaled ? 3 : 2, h, g, off)) return false;
    int32 const mx = std::abs(off[0]) > 0.5 ? int32(std::lround(off[0])) : 0;
    int32 const my = std::abs(off[1]) > 0.5 ? int32(std::lround(off[1])) : 0;
    int32 const mk = scaled && std::abs(off[2]) > 0.5 ? int32(std::lround(off[2])) : 0;
    if (mx == 0 && my == 0 && mk == 0) {
      out = {x, y, k, off[0], off[1], off[2], v + 0.5 * (g[0] * off[0] + g[1] * off[1] + g[2] * off[2]),
             h[0][0] + h[1][1], h[0][0] * h[1][1] - h[0][1] * h[1][0]};
      return true;
    }
    x += mx;
    y += my;
    k += mk;
    if (x < 1 || y < 1 || x > cols - 2 || y > rows - 2 || k < kmin || k > kmax) return false;
  }
  return false;
}

} // namespace vw::ip::detail

#endif // VW_INTERESTPOINT_LOCALIZE_H
