// Modes 2 and 3 of SubpixelView: a per-pixel affine warp of the right window onto the left
// one, estimated by EM, coarse to fine.
//
// The model: left(u) = right(W(u)) + noise over the window, u the offset from the pixel,
// W(u) = c + A u with c the matched position (pixel + disparity) and A near the identity
// (the local slope of the disparity foreshortens the window). Each level solves for the six
// parameters by Gauss-Newton in the inverse compositional form (Baker & Matthews): the
// linearization is taken on the left template, whose gradients stay fixed, and each step
// W <- W o dW^-1. The EM wraps it:
//   E-step  mode 2: the noise variance sigma² of the Gaussian-weighted residuals;
//           mode 3: each residual's probability of being an inlier of N(0, sigma²) rather
//           than an outlier whose |residual| follows a gamma law, and the mixture's
//           parameters (inlier share, sigma², gamma shape and scale by moments);
//   M-step  the MAP step under a Gaussian prior on A - I (std kPriorSigma): the data term is
//           weighted by 1 / sigma² (and by the inlier probabilities in mode 3).
// Mode 3 starts each level's mixture robustly (sigma from the median absolute residual). The
// coarse levels (windows of half, then a quarter of the kernel) only seed the next one: a
// coarse level that fails or strays more than kSeedReach from the input is dropped.
// The loops over the window run on arrays (structure of arrays, sized once per tile), the
// sums in kLanes independent partial sums, so the compiler vectorizes them (the gather of
// the bilinear taps stays scalar); the hot ones are compiled for AVX2 too (VW_TARGET_CLONES).
// A pixel's arithmetic never depends on the tile: positions are relative to the pixel.
#include <vw/Stereo/detail/SubpixelKernels.h>

#include <vw/Core/detail/TargetClones.h>

#include <algorithm>
#include <bit>
#include <cmath>

namespace vw::stereo::detail {
namespace {

constexpr int32 kLanes = 8;
constexpr double kPriorSigma = 0.1;  // prior std of each entry of A - I
// Coarse levels only seed the next one: a few iterations do.
constexpr int32 kMaxIterations[kSubpixelLevels] = {20, 5, 5};
constexpr double kSeedReach = 1.0;  // full-resolution pixels: a correct integer disparity is closer
constexpr double kShiftTolerance = 1e-3;  // converged: the step moves the centre less (level px)...
constexpr double kWarpTolerance = 1e-2;   // ...and the window's edge less than this relative to it

/// Σ a[i] b[i], in kLanes partial sums added in a fixed order.
inline float dot(float const* a, float const* b, int32 n) {
  float acc[kLanes] = {};
  int32 i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (int32 l = 0; l < kLanes; ++l) acc[l] += a[i + l] * b[i + l];
  for (int32 l = 0; i < n; ++i, ++l) acc[l] += a[i] * b[i];
  float s = 0;
  for (float v : acc) s += v;
  return s;
}

/// Σ a[i] b[i] c[i] the same way.
inline float dot3(float const* a, float const* b, float const* c, int32 n) {
  float acc[kLanes] = {};
  int32 i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (int32 l = 0; l < kLanes; ++l) acc[l] += a[i + l] * b[i + l] * c[i + l];
  for (int32 l = 0; i < n; ++i, ++l) acc[l] += a[i] * b[i] * c[i];
  float s = 0;
  for (float v : acc) s += v;
  return s;
}

/// e^x for x in [-80, 80], to 2e-6 relative, with no call (vectorizable): 2^(x log2 e) split
/// into an integer power, put in the exponent bits, and a polynomial of the fraction.
inline float fast_exp(float x) {
  float const y = x * 1.44269504f;
  int32 n = int32(y);
  n -= int32(float(n) > y);
  float const f = y - float(n);
  float const p = 1.0f + f * (0.693147182f + f * (0.240226507f + f * (0.0555041087f + f * (0.00961812911f +
                  f * (0.00133335581f + f * (0.000154035304f + f * 0.0000152527339f))))));
  return std::bit_cast<float>(std::bit_cast<int32>(p) + (n << 23));
}

/// ln x for finite x > 0, to 1e-7 absolute, with no call: the exponent bits, and
/// 2 atanh((m - 1) / (m + 1)) for the mantissa m taken into [0.707, 1.414).
inline float fast_log(float x) {
  int32 const bits = std::bit_cast<int32>(x);
  int32 e = ((bits >> 23) & 0xff) - 127;
  float m = std::bit_cast<float>((bits & 0x007fffff) | 0x3f800000);
  int32 const big = int32(m > 1.41421356f);
  e += big;
  m *= 1.0f - 0.5f * float(big);
  float const t = (m - 1) / (m + 1), t2 = t * t;
  float const series = 2 * t * (1 + t2 * (1 / 3.0f + t2 * (1 / 5.0f + t2 * (1 / 7.0f + t2 * (1 / 9.0f)))));
  return float(e) * 0.693147181f + series;
}

/// e[i] = right(c + A (u[i], v[i])) - t[i], bilinear; `base` points at the right level's
/// pixel at the window centre's floor, (fx, fy) is the centre's fraction past it. Three
/// passes, so that the two without memory lookups vectorize (the compilers do not vectorize
/// the gather itself for x86 by default): the taps' places and fractions, the taps, the blend.
/// idx, fx, fy and tap (4 n) are work arrays.
VW_TARGET_CLONES void sample_residuals(float const* base, int32 stride, float fx0, float fy0, float a00, float a01,
                                       float a10, float a11, float const* u, float const* v, float const* t,
                                       int32 n, int32* idx, float* fx, float* fy, float* tap, float* e) {
  for (int32 i = 0; i < n; ++i) {
    float const qx = fx0 + a00 * u[i] + a01 * v[i], qy = fy0 + a10 * u[i] + a11 * v[i];
    // floor without a call: truncate, then step down where that rounded up.
    int32 ix = int32(qx), iy = int32(qy);
    ix -= int32(float(ix) > qx);
    iy -= int32(float(iy) > qy);
    fx[i] = qx - float(ix);
    fy[i] = qy - float(iy);
    idx[i] = iy * stride + ix;
  }
  for (int32 i = 0; i < n; ++i) {
    float const* r = base + idx[i];
    tap[4 * i] = r[0];
    tap[4 * i + 1] = r[1];
    tap[4 * i + 2] = r[stride];
    tap[4 * i + 3] = r[stride + 1];
  }
  for (int32 i = 0; i < n; ++i) {
    float const* p = tap + 4 * i;
    float const top = p[0] + fx[i] * (p[1] - p[0]), bottom = p[2] + fx[i] * (p[3] - p[2]);
    e[i] = top + fy[i] * (bottom - top) - t[i];
  }
}

/// g[i] = P(inlier | e[i]) = 1 / (1 + exp(diff)), diff = log of the outlier's density over
/// the inlier's: c0 + km1 ln(|e| + tiny) - |e| / theta + e² / (2 var) (ee = e²).
VW_TARGET_CLONES void inlier_probabilities(float const* e, float const* ee, int32 n, float c0, float km1,
                                           float invtheta, float inv2var, float tiny, float* g) {
  if (km1 == 0) {
    for (int32 i = 0; i < n; ++i) {
      float const diff = c0 - std::abs(e[i]) * invtheta + ee[i] * inv2var;
      g[i] = 1.0f / (1.0f + fast_exp(std::min(std::max(diff, -80.0f), 80.0f)));
    }
  } else {
    for (int32 i = 0; i < n; ++i) {
      float const a = std::abs(e[i]);
      float const diff = c0 + km1 * fast_log(std::max(a + tiny, 1e-30f)) - a * invtheta + ee[i] * inv2var;
      g[i] = 1.0f / (1.0f + fast_exp(std::min(std::max(diff, -80.0f), 80.0f)));
    }
  }
}

/// The Gauss-Newton matrix of weights om: wsd[k] = om sd[k], h = Σ wsd[k] sd[l].
VW_TARGET_CLONES void weighted_normal_matrix(float const* om, float* const* sd, float* const* wsd, int32 n,
                                             double h[6][6]) {
  for (int k = 0; k < 6; ++k) {
    for (int32 i = 0; i < n; ++i) wsd[k][i] = om[i] * sd[k][i];
    for (int l = 0; l <= k; ++l) h[k][l] = h[l][k] = dot(wsd[k], sd[l], n);
  }
}

/// r[k] = Σ wsd[k] e.
VW_TARGET_CLONES void weighted_gradient(float* const* wsd, float const* e, int32 n, double r[6]) {
  for (int k = 0; k < 6; ++k) r[k] = dot(wsd[k], e, n);
}

/// Solves M x = r in place (r becomes x) for a symmetric 6 x 6 M by Cholesky; false when a
/// pivot is not clearly positive (no texture along some parameter).
bool solve6(double m[6][6], double r[6]) {
  double scale = 0;
  for (int i = 0; i < 6; ++i) scale = std::max(scale, m[i][i]);
  if (!(scale > 0)) return false;
  for (int j = 0; j < 6; ++j) {
    double d = m[j][j];
    for (int k = 0; k < j; ++k) d -= m[j][k] * m[j][k];
    if (!(d > 1e-10 * scale)) return false;
    m[j][j] = std::sqrt(d);
    for (int i = j + 1; i < 6; ++i) {
      double s = m[i][j];
      for (int k = 0; k < j; ++k) s -= m[i][k] * m[j][k];
      m[i][j] = s / m[j][j];
    }
  }
  for (int i = 0; i < 6; ++i) {
    double s = r[i];
    for (int k = 0; k < i; ++k) s -= m[i][k] * r[k];
    r[i] = s / m[i][i];
  }
  for (int i = 5; i >= 0; --i) {
    double s = r[i];
    for (int k = i + 1; k < 6; ++k) s -= m[k][i] * r[k];
    r[i] = s / m[i][i];
  }
  return true;
}

/// The gamma/Gaussian mixture of mode 3 (on e: inlier N(0, var); outlier |e| ~ Gamma(k, theta),
/// either sign).
struct Mixture {
  double share = 0.9, var = 1, k = 1, theta = 1;
};

/// The mixture to start a level's EM from, robustly: sigma from the median absolute residual
/// (so the outliers are outside it from the first step), the gamma from the residuals beyond
/// 2.5 sigma (an exponential of mean 3 sigma when there are none). scratch: n floats.
Mixture initial_mixture(float const* residuals, int32 n, double var_floor, float* e) {
  for (int32 i = 0; i < n; ++i) e[i] = std::abs(residuals[i]);
  std::nth_element(e, e + n / 2, e + n);
  Mixture mix;
  double const sigma = 1.4826 * e[n / 2];
  mix.var = std::max(sigma * sigma, var_floor);
  double const cut = 2.5 * std::sqrt(mix.var);
  double sa = 0, saa = 0;
  int32 count = 0;
  for (int32 i = 0; i < n; ++i)
    if (e[i] > cut) sa += e[i], saa += double(e[i]) * e[i], ++count;
  mix.share = std::clamp(1.0 - double(count) / n, 0.5, 0.95);
  mix.k = 1;
  mix.theta = 3 * std::sqrt(mix.var);
  if (count >= 3) {
    double const mean = sa / count, spread = saa / count - mean * mean;
    if (spread > 0) mix.k = std::clamp(mean * mean / spread, 1.0, 50.0);
    mix.theta = mean / mix.k;
  }
  return mix;
}

}  // namespace

AffineRefiner::AffineRefiner(SubpixelParams const& p, int32 levels) : m_p(p), m_levels(levels) {
  std::size_t most = 0;
  for (int32 l = 0; l < levels; ++l) {
    Level lv;
    lv.win = subpixel_window(p, l);
    std::size_t const n = std::size_t(lv.win.n_x) * lv.win.n_y;
    most = std::max(most, n);
    lv.u.resize(n);
    lv.v.resize(n);
    lv.w.resize(n);
    // A Gaussian window of std a quarter of the window's size on each axis.
    double const sx = lv.win.n_x / 4.0, sy = lv.win.n_y / 4.0;
    for (int32 j = 0, i = 0; j < lv.win.n_y; ++j)
      for (int32 k = 0; k < lv.win.n_x; ++k, ++i) {
        double const u = lv.win.lo_x + k, v = lv.win.lo_y + j;
        lv.u[i] = float(u);
        lv.v[i] = float(v);
        lv.w[i] = float(std::exp(-0.5 * (u * u / (sx * sx) + v * v / (sy * sy))));
      }
    m_level.push_back(std::move(lv));
  }
  m_patch.resize(std::size_t(subpixel_window(p, 0).n_x + 2) * (subpixel_window(p, 0).n_y + 2));
  for (auto* a : {&m_t, &m_gx, &m_gy, &m_e, &m_om, &m_tmp}) a->resize(most);
  m_idx.resize(most);
  m_tap.resize(4 * most);
  for (int k = 0; k < 6; ++k) {
    m_sd[k].resize(most);
    m_wsd[k].resize(most);
  }
}

void AffineRefiner::set_template(Level const& lv, LevelBuffer const& left, double cx, double cy) {
  LevelWindow const& w = lv.win;
  // The window with a one-pixel border, bilinear at the (fractional, on coarse levels) centre:
  // the same four weights for every pixel.
  double const fx0 = std::floor(cx), fy0 = std::floor(cy);
  float const fx = float(cx - fx0), fy = float(cy - fy0);
  float const w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy, w11 = fx * fy;
  int32 const px = w.n_x + 2, py = w.n_y + 2, stride = left.stride();
  for (int32 j = 0; j < py; ++j) {
    float const* r = left.at(int32(fx0) + w.lo_x - 1, int32(fy0) + w.lo_y - 1 + j);
    float* out = &m_patch[std::size_t(j) * px];
    for (int32 i = 0; i < px; ++i) out[i] = w00 * r[i] + w10 * r[i + 1] + w01 * r[i + stride] + w11 * r[i + stride + 1];
  }
  // Values and central-difference gradients over the window.
  for (int32 j = 0, i = 0; j < w.n_y; ++j) {
    float const* c = &m_patch[std::size_t(j + 1) * px + 1];
    for (int32 k = 0; k < w.n_x; ++k, ++i) {
      m_t[i] = c[k];
      m_gx[i] = 0.5f * (c[k + 1] - c[k - 1]);
      m_gy[i] = 0.5f * (c[k + px] - c[k - px]);
    }
  }
  // The steepest-descent images: d(template)/d(parameter), parameters (a00 - 1, a01, c_x,
  // a10, a11 - 1, c_y).
  int32 const n = w.n_x * w.n_y;
  for (int32 i = 0; i < n; ++i) {
    m_sd[0][i] = m_gx[i] * lv.u[i];
    m_sd[1][i] = m_gx[i] * lv.v[i];
    m_sd[2][i] = m_gx[i];
    m_sd[3][i] = m_gy[i] * lv.u[i];
    m_sd[4][i] = m_gy[i] * lv.v[i];
    m_sd[5][i] = m_gy[i];
  }
}

bool AffineRefiner::solve_level(Level const& lv, int32 level, LevelBuffer const& left, LevelBuffer const& right,
                                double cx, double cy, Vector2f d0) {
  int32 const n = lv.win.n_x * lv.win.n_y;
  double const s = std::ldexp(1.0, -level);
  set_template(lv, left, cx, cy);
  float const* w = lv.w.data();
  double wsum = 0;
  for (int32 i = 0; i < n; ++i) wsum += w[i];
  double const tvar = dot3(w, m_t.data(), m_t.data(), n) / wsum;
  double const var_floor = 1e-10 * tvar + 1e-30;
  bool const robust = m_p.mode == 3;
  float* sd[6];
  float* wsd[6];
  for (int k = 0; k < 6; ++k) sd[k] = m_sd[k].data(), wsd[k] = m_wsd[k].data();

  // Mode 2: the Gauss-Newton matrix of the template is fixed for the level.
  double h[6][6];
  if (!robust) weighted_normal_matrix(w, sd, wsd, n, h);

  Mixture mix;
  float* e = m_e.data();
  float* ee = m_tmp.data();
  for (int32 it = 0; it < kMaxIterations[level]; ++it) {
    // Sample the right level at the warped window. Positions are taken from the integer
    // pixel at or below the window's centre, so their rounding depends on the pixel, not on
    // where the tile's crop starts.
    double const gx = cx + m_tr[0] * s, gy = cy + m_tr[1] * s;
    double const ax = std::floor(gx), ay = std::floor(gy);
    sample_residuals(right.at(int32(ax), int32(ay)), right.stride(), float(gx - ax), float(gy - ay), float(m_a[0]),
                     float(m_a[1]), float(m_a[2]), float(m_a[3]), lv.u.data(), lv.v.data(), m_t.data(), n,
                     m_idx.data(), m_gx.data(), m_gy.data(), m_tap.data(), e);

    // E-step.
    for (int32 i = 0; i < n; ++i) ee[i] = e[i] * e[i];
    double const wee = dot(w, ee, n);
    if (!robust) {
      mix.var = std::max(wee / wsum, var_floor);
    } else {
      if (it == 0) mix = initial_mixture(e, n, var_floor, m_tap.data());
      // g = P(inlier | e) from the log densities of outlier and inlier.
      double const in0 = std::log(mix.share) - 0.5 * std::log(2 * M_PI * mix.var);
      double const out0 = std::log(1 - mix.share) - std::lgamma(mix.k) - mix.k * std::log(mix.theta) - std::log(2.0);
      float* g = m_om.data();
      inlier_probabilities(e, ee, n, float(out0 - in0), float(mix.k - 1), float(1 / mix.theta), float(0.5 / mix.var),
                           float(1e-6 * std::sqrt(mix.var)), g);
      // The mixture's parameters from these probabilities (weighted by the window).
      double const win = dot(w, g, n), wout = wsum - win;
      double const wgee = dot3(w, g, ee, n);
      if (win > 1e-6 * wsum) mix.var = std::max(wgee / win, var_floor);
      mix.share = std::clamp(win / wsum, 0.3, 0.999);
      if (wout > 1e-6 * wsum) {
        // The outliers' moments of |e|, as the whole window's less the inliers' share.
        float* ae = m_tap.data();
        for (int32 i = 0; i < n; ++i) ae[i] = std::abs(e[i]);
        double const sa = dot(w, ae, n) - dot3(w, g, ae, n), saa = wee - wgee;
        double const mean = sa / wout, spread = std::max(saa / wout - mean * mean, 1e-12 * mean * mean + 1e-30);
        mix.k = std::clamp(mean * mean / spread, 1.0, 50.0);
        mix.theta = std::max(mean / mix.k, 1e-12);
      }
      for (int32 i = 0; i < n; ++i) g[i] *= w[i];
      weighted_normal_matrix(g, sd, wsd, n, h);
    }

    // M-step: (H / var + P) dp = b / var + P (a - I).
    double m[6][6], r[6];
    weighted_gradient(wsd, e, n, r);
    double const iv = 1 / mix.var, prior = 1 / (kPriorSigma * kPriorSigma);
    for (int k = 0; k < 6; ++k) {
      for (int l = 0; l < 6; ++l) m[k][l] = h[k][l] * iv;
      r[k] *= iv;
    }
    double const dev[6] = {m_a[0] - 1, m_a[1], 0, m_a[2], m_a[3] - 1, 0};
    for (int k : {0, 1, 3, 4}) {
      m[k][k] += prior;
      r[k] += prior * dev[k];
    }
    // A disabled axis keeps its translation.
    for (int k : {2, 5}) {
      if ((k == 2 ? m_p.do_h : m_p.do_v)) continue;
      for (int l = 0; l < 6; ++l) m[k][l] = m[l][k] = 0;
      m[k][k] = 1;
      r[k] = 0;
    }
    if (!solve6(m, r)) return false;

    // W <- W o dW^-1: A' = A (I + D)^-1, c' = c - A' delta.
    double const d00 = 1 + r[0], d01 = r[1], d10 = r[3], d11 = 1 + r[4];
    double const det = d00 * d11 - d01 * d10;
    if (!(std::abs(det) > 1e-6)) return false;
    double const i00 = d11 / det, i01 = -d01 / det, i10 = -d10 / det, i11 = d00 / det;
    double const na[4] = {m_a[0] * i00 + m_a[1] * i10, m_a[0] * i01 + m_a[1] * i11, m_a[2] * i00 + m_a[3] * i10,
                          m_a[2] * i01 + m_a[3] * i11};
    double const step_x = na[0] * r[2] + na[1] * r[5], step_y = na[2] * r[2] + na[3] * r[5];
    std::copy(na, na + 4, m_a);
    if (m_p.do_h) m_tr[0] -= step_x / s;
    if (m_p.do_v) m_tr[1] -= step_y / s;

    // Divergence: the next samples would leave the bounds the tile's crops were made for.
    if (!(std::abs(m_tr[0] - d0.x()) <= kSubpixelMaxDrift && std::abs(m_tr[1] - d0.y()) <= kSubpixelMaxDrift))
      return false;
    if (!(std::abs(m_a[0] - 1) <= kSubpixelMaxDeform && std::abs(m_a[1]) <= kSubpixelMaxDeform &&
          std::abs(m_a[2]) <= kSubpixelMaxDeform && std::abs(m_a[3] - 1) <= kSubpixelMaxDeform))
      return false;
    double const reach = std::max(lv.win.n_x, lv.win.n_y) / 2.0;
    double const warp = reach * (std::abs(r[0]) + std::abs(r[1]) + std::abs(r[3]) + std::abs(r[4]));
    if (std::abs(step_x) + std::abs(step_y) < kShiftTolerance && warp < kWarpTolerance) break;
  }
  return true;
}

bool AffineRefiner::refine(int32 x, int32 y, Vector2f d, LevelBuffer const* left, LevelBuffer const* right,
                           Vector2f& out) {
  m_a[0] = 1, m_a[1] = 0, m_a[2] = 0, m_a[3] = 1;
  m_tr[0] = d.x(), m_tr[1] = d.y();
  for (int32 l = m_levels - 1; l >= 0; --l) {
    double const s = std::ldexp(1.0, -l);
    if (solve_level(m_level[l], l, left[l], right[l], x * s, y * s, d) &&
        (l == 0 || (std::abs(m_tr[0] - d.x()) <= kSeedReach && std::abs(m_tr[1] - d.y()) <= kSeedReach)))
      continue;
    if (l == 0) return false;
    // A coarse level only seeds the next one: when it fails (its blur and aliasing leave
    // too little texture) or strays farther than a correct integer disparity can be off, the
    // next level starts again from the input.
    m_a[0] = 1, m_a[1] = 0, m_a[2] = 0, m_a[3] = 1;
    m_tr[0] = d.x(), m_tr[1] = d.y();
  }
  out = Vector2f(float(m_tr[0]), float(m_tr[1]));
  return true;
}

}  // namespace vw::stereo::detail
