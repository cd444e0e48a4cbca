// The per-point kernel of the SIFT descriptor: one 4x4x8 histogram of gradient directions.
// Kept on its own so that other gradient-histogram descriptors can share it.
// Internals (namespace detail), installed because the public templates use them.
#ifndef VW_INTERESTPOINT_SIFTHISTOGRAM_H
#define VW_INTERESTPOINT_SIFTHISTOGRAM_H

#include <vw/FundamentalTypes.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

namespace vw::ip::detail {

constexpr int sift_cells = 4, sift_bins = 8;
constexpr int sift_length = sift_cells * sift_cells * sift_bins;

/// The SIFT descriptor (Lowe 2004) at (x, y), `scale` and `orientation` (radians) from a
/// gradient magnitude and direction image (row-major, `stride` pixels between rows): the
/// window, rotated to the orientation, holds 4x4 cells of 3 * scale pixels; every gradient
/// within it is weighted by a Gaussian of half the window's width and spread trilinearly
/// over the 2x2 cells and 2 direction bins (of 8) around it. The 128 values are normalized
/// to unit length, clamped at 0.2 and normalized again. Cell row r, column c and bin o go to
/// out[(r * 4 + c) * 8 + o]; rows run along the orientation's normal, columns along it.
template <class T>
void sift_histogram(T const* magnitude, T const* direction, int32 cols, int32 rows, std::ptrdiff_t stride, double x,
                    double y, double scale, double orientation, float* out) {
  constexpr double two_pi = 2 * std::numbers::pi;
  double const cell = 3 * std::max(scale, 0.5);
  int32 const radius = int32(std::lround(cell * std::numbers::sqrt2 * (sift_cells + 1) * 0.5));
  double const c = std::cos(orientation) / cell, s = std::sin(orientation) / cell;
  double const wscale = -1.0 / (2 * (0.5 * sift_cells) * (0.5 * sift_cells));
  double hist[sift_length] = {};
  int32 const cx = int32(std::lround(x)), cy = int32(std::lround(y));
  int32 const x0 = std::max(cx - radius, 0), x1 = std::min(cx + radius, cols - 1);
  int32 const y0 = std::max(cy - radius, 0), y1 = std::min(cy + radius, rows - 1);
  for (int32 j = y0; j <= y1; ++j) {
    T const* mag = magnitude + std::ptrdiff_t(j) * stride;
    T const* dir = direction + std::ptrdiff_t(j) * stride;
    double const dy = j - y;
    for (int32 i = x0; i <= x1; ++i) {
      if (mag[i] == 0) continue;
      double const dx = i - x;
      // The offset in the point's frame, in cells.
      double const u = c * dx + s * dy, v = -s * dx + c * dy;
      double const rbin = v + 0.5 * sift_cells - 0.5, cbin = u + 0.5 * sift_cells - 0.5;
      if (!(rbin > -1 && rbin < sift_cells && cbin > -1 && cbin < sift_cells)) continue;
      double a = double(dir[i]) - orientation;
      a -= two_pi * std::floor(a / two_pi);
      double const obin = a * (sift_bins / two_pi);
      double const w = double(mag[i]) * std::exp((u * u + v * v) * wscale);
      int const r0 = int(std::floor(rbin)), c0 = int(std::floor(cbin)), o0 = int(std::floor(obin));
      double const dr = rbin - r0, dc = cbin - c0, dobin = obin - o0;
      for (int ir = 0; ir < 2; ++ir) {
        int const r = r0 + ir;
        if (r < 0 || r >= sift_cells) continue;
        double const wr = w * (ir ? dr : 1 - dr);
        for (int ic = 0; ic < 2; ++ic) {
          int const cc = c0 + ic;
          if (cc < 0 || cc >= sift_cells) continue;
          double const wc = wr * (ic ? dc : 1 - dc);
          double* h = hist + (r * sift_cells + cc) * sift_bins;
          h[o0 % sift_bins] += wc * (1 - dobin);
          h[(o0 + 1) % sift_bins] += wc * dobin;
        }
      }
    }
  }
  auto normalize = [&] {
    double n2 = 0;
    for (double h : hist) n2 += h * h;
    double const inv = n2 > 0 ? 1 / std::sqrt(n2) : 0;
    for (double& h : hist) h *= inv;
  };
  normalize();
  for (double& h : hist) h = std::min(h, 0.2);
  normalize();
  for (int k = 0; k < sift_length; ++k) out[k] = float(hist[k]);
}

} // namespace vw::ip::detail

#endif // VW_INTERESTPOINT_SIFTHISTOGRAM_H
