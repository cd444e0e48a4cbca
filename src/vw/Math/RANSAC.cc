// The sampling half of RANSAC.h: minimal samples without repeats, and the adaptive count.
#include <vw/Math/RANSAC.h>
#include <vw/Core/detail/TargetClones.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace vw::math::detail {
namespace {

// C(n, m), or cap + 1 when it exceeds cap.
std::size_t combinations(std::size_t n, std::size_t m, std::size_t cap) {
  long double c = 1;
  for (std::size_t k = 0; k < m; ++k) {
    c = c * (long double)(n - k) / (long double)(k + 1);
    if (c > (long double)cap) return cap + 1;
  }
  return std::size_t(std::llround(c));
}

// A key for a sorted sample: exact for up to four indices below 2^16, else a hash (a
// collision only makes the sampler skip a sample it has not drawn).
uint64 sample_key(std::vector<std::size_t> const& sorted) {
  if (sorted.size() <= 4 && sorted.back() < (1u << 16)) {
    uint64 k = 0;
    for (std::size_t i : sorted) k = (k << 16) | uint64(i);
    return k;
  }
  uint64 h = 0xcbf29ce484222325ull;
  for (std::size_t i : sorted) h = (h ^ uint64(i)) * 0x100000001b3ull;
  return h;
}

__extension__ using u128 = unsigned __int128;  // GCC and Clang

} // namespace

MinimalSampler::MinimalSampler(std::size_t n, std::size_t m, uint64 seed, std::size_t budget)
    : m_n(n), m_m(m), m_exhaustive(combinations(n, m, budget) <= budget), m_rng(seed) {
  if (m == 0 || m > n)
    vw_throw(LogicErr() << "MinimalSampler: samples of " << m << " out of " << n);
  m_perm.resize(m_exhaustive ? m : n);
  std::iota(m_perm.begin(), m_perm.end(), std::size_t(0));
}

uint64 MinimalSampler::bounded(uint64 k) {
  // Lemire's multiply-and-reject: exact, and the same on every platform (unlike the
  // standard distributions, whose algorithms are unspecified).
  u128 p = (u128)m_rng() * k;
  uint64 low = uint64(p);
  if (low < k) {
    uint64 const t = (0 - k) % k;
    while (low < t) {
      p = (u128)m_rng() * k;
      low = uint64(p);
    }
  }
  return uint64(p >> 64);
}

bool MinimalSampler::next(std::vector<std::size_t>& idx) {
  if (m_done) return false;
  idx.resize(m_m);
  if (m_exhaustive) {  // the current combination, then advance to the next
    std::copy(m_perm.begin(), m_perm.end(), idx.begin());
    std::size_t i = m_m;
    while (i > 0 && m_perm[i - 1] == m_n - m_m + i - 1) --i;
    if (i == 0) {
      m_done = true;
    } else {
      ++m_perm[i - 1];
      for (std::size_t j = i; j < m_m; ++j) m_perm[j] = m_perm[j - 1] + 1;
    }
    return true;
  }
  std::vector<std::size_t>& sorted = m_sorted;
  sorted.resize(m_m);
  for (int attempt = 0;; ++attempt) {
    for (std::size_t k = 0; k < m_m; ++k)  // partial Fisher-Yates: m distinct indices
      std::swap(m_perm[k], m_perm[k + std::size_t(bounded(m_n - k))]);
    std::copy(m_perm.begin(), m_perm.begin() + std::ptrdiff_t(m_m), sorted.begin());
    std::sort(sorted.begin(), sorted.end());
    // More samples exist than the budget, so unseen ones remain; after many repeats in a
    // row (a nearly exhausted small space) take the sample anyway.
    if (m_seen.insert(sample_key(sorted)).second || attempt == 100) break;
  }
  std::copy(m_perm.begin(), m_perm.begin() + std::ptrdiff_t(m_m), idx.begin());
  return true;
}

// Compiled with -fno-math-errno -fno-trapping-math (CMakeLists.txt), so that the square
// root and the choice below vectorize; neither option changes a value. Cloned for AVX2 and
// the baseline, picked at load time: IEEE +, *, /, sqrt give the same bits in any vector
// width, and -ffp-contract=off forbids fused multiply-adds, so the errors are those of the
// metric's own operator(), the same arithmetic in the same order.
VW_TARGET_CLONES
void homogeneous_errors_2d(double const* h, double const* cols, std::size_t n, double* __restrict out) {
  double const h0 = h[0], h1 = h[1], h2 = h[2], h3 = h[3], h4 = h[4], h5 = h[5], h6 = h[6],
               h7 = h[7], h8 = h[8];
  double const* __restrict x = cols;
  double const* __restrict y = x + n;
  double const* __restrict w = y + n;
  double const* __restrict u = w + n;
  double const* __restrict v = u + n;
  double const inf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    double const q0 = h0 * x[i] + h1 * y[i] + h2 * w[i];
    double const q1 = h3 * x[i] + h4 * y[i] + h5 * w[i];
    double const q2 = h6 * x[i] + h7 * y[i] + h8 * w[i];
    double const dx = q0 / q2 - u[i], dy = q1 / q2 - v[i];
    double const e = std::sqrt(dx * dx + dy * dy);
    out[i] = q2 == 0 ? inf : e;
  }
}

VW_TARGET_CLONES
std::size_t count_inliers(double const* __restrict e, std::size_t n, double threshold) {
  std::size_t c = 0;
  for (std::size_t i = 0; i < n; ++i) c += e[i] < threshold;
  return c;
}

double inlier_error_sum(double const* e, std::size_t n, double threshold) {
  double s = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (e[i] < threshold) s += e[i];
  return s;
}

std::size_t adaptive_iterations(std::size_t inliers, std::size_t n, std::size_t m,
                                double confidence, std::size_t cap) {
  double const p = std::pow(double(inliers) / double(n), double(m));  // all-inlier sample
  if (p >= 1) return 1;
  if (p <= 0) return cap;
  double const k = std::ceil(std::log(1 - confidence) / std::log1p(-p));
  return k >= double(cap) ? cap : std::max<std::size_t>(1, std::size_t(k));
}

} // namespace vw::math::detail
