// The dominant gradient directions around a point: the orientation assignment of the
// scale-space detectors (a histogram of gradient directions, as in Lowe's SIFT).
// Internals (namespace detail), installed because the public templates use them.
#ifndef VW_INTERESTPOINT_ORIENTATION_H
#define VW_INTERESTPOINT_ORIENTATION_H

#include <vw/InterestPoint/ImageInterestData.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace vw::ip {

/// The directions (radians in (-pi, pi], atan2(dy, dx) with y down the rows) of the peaks
/// of the gradient-direction histogram around (x, y) in data's pixels: 36 bins, gradients
/// weighted by their magnitude and a Gaussian of 1.5 sigma (out to 3 of those), each
/// spread linearly over its two nearest bins, the histogram smoothed twice by [1 2 1] / 4.
/// Every local peak of at least 80 % of the highest counts, refined by a parabola through
/// it and its neighbours, strongest first; none when the window has no gradient.
template <class T>
std::vector<float> dominant_orientations(ImageInterestData<T> const& data, float x, float y, float sigma) {
  constexpr int bins = 36;
  constexpr double two_pi = 2 * std::numbers::pi;
  constexpr double bin_width = two_pi / bins;
  double const sw = 1.5 * std::max(sigma, 0.5f);
  int32 const radius = int32(std::ceil(3 * sw));
  int32 const cx = int32(std::lround(x)), cy = int32(std::lround(y));
  int32 const x0 = std::max(cx - radius, 0), x1 = std::min(cx + radius, data.cols() - 1);
  int32 const y0 = std::max(cy - radius, 0), y1 = std::min(cy + radius, data.rows() - 1);
  double const inv = -1.0 / (2 * sw * sw);
  std::array<double, bins> hist{};
  for (int32 j = y0; j <= y1; ++j) {
    T const* mag = &data.magnitude(0, j);
    T const* ori = &data.orientation(0, j);
    double const dy = j - y;
    for (int32 i = x0; i <= x1; ++i) {
      double const dx = i - x, r2 = dx * dx + dy * dy;
      if (r2 > double(radius) * radius || mag[i] == 0) continue;
      double const w = double(mag[i]) * std::exp(r2 * inv);
      double a = double(ori[i]) / bin_width;
      if (a < 0) a += bins;
      double const fa = std::floor(a);
      double const t = a - fa;
      int const b = int(fa) % bins;
      hist[b] += w * (1 - t);
      hist[(b + 1) % bins] += w * t;
    }
  }
  for (int pass = 0; pass < 2; ++pass) {
    std::array<double, bins> s{};
    for (int b = 0; b < bins; ++b)
      s[b] = 0.25 * hist[(b + bins - 1) % bins] + 0.5 * hist[b] + 0.25 * hist[(b + 1) % bins];
    hist = s;
  }
  double const top = *std::max_element(hist.begin(), hist.end());
  std::vector<std::pair<double, float>> peaks;  // (count, angle)
  if (!(top > 0)) return {};
  for (int b = 0; b < bins; ++b) {
    double const l = hist[(b + bins - 1) % bins], c = hist[b], r = hist[(b + 1) % bins];
    if (!(c > l && c >= r && c >= 0.8 * top)) continue;
    double const denom = l - 2 * c + r;
    double const off = denom < 0 ? 0.5 * (l - r) / denom : 0;
    double angle = (b + off) * bin_width;
    if (angle > std::numbers::pi) angle -= two_pi;
    peaks.emplace_back(c, float(angle));
  }
  std::stable_sort(peaks.begin(), peaks.end(), [](auto const& a, auto const& b) { return a.first > b.first; });
  std::vector<float> out;
  for (auto const& p : peaks) out.push_back(p.second);
  return out;
}

} // namespace vw::ip

#endif // VW_INTERESTPOINT_ORIENTATION_H
