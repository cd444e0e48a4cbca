// RANdom SAmple Consensus (§11.7 of the guide): a transform fitted to matches that include
// outliers.
//
//   RandomSampleConsensus<HomographyFittingFunctor, InterestPointErrorMetric>
//       ransac(HomographyFittingFunctor(), InterestPointErrorMetric(), 3.0);
//   Matrix<double> H = ransac(p1, p2);                   // std::vector<Vector3> each
//   std::vector<int> inliers = ransac.inlier_indices(H, p1, p2);
//
// The algorithm, run by operator()(p1, p2, iterations):
//   1. Each iteration fits a minimal sample (fit.min_elements_needed_for_fit pairs, distinct
//      indices, and no sample drawn twice) and counts its inliers: the pairs with
//      err(H, p1[i], p2[i]) < inlier_threshold (strict). The most inliers wins (ties: the
//      smaller sum of inlier errors). A sample whose fit throws MathErr (a degenerate
//      configuration) counts as an iteration and is skipped.
//   2. iterations > 0 runs that many samples. iterations = 0 (the default) stops adaptively:
//      after k samples, where k is the smallest number with (1 - w^m)^k <= 1 - confidence for
//      the best inlier ratio w so far and the sample size m, i.e. when the chance of never
//      having drawn an all-inlier sample is below 1 - confidence (default confidence 0.999,
//      so 1e-3), and at most max_iterations (default 10000) samples. When the number of
//      distinct samples C(n, m) is within the iteration budget all of them are tried, in order.
//   3. The winner is refitted on its inliers (with the winner as seed, when the functor takes
//      one), and again on the new inliers while their number grows (at most 10 rounds); a
//      refit with fewer inliers is not taken. The result is the transform that selects the
//      inliers inlier_indices(H, p1, p2) reports.
// The samples come from a std::mt19937_64 seeded with seed() (a fixed default; set_seed
// changes it), restarted at every call: the same inputs and seed draw the same samples on
// every platform and give the same result. Nothing reads the clock.
//
// Containers: random access with resize() (std::vector) of Vector3 (x, y, w) or Vector2, p1
// and p2 of the same length; the samples and inlier sets passed to the functor are of the
// same type. With InterestPointErrorMetric (HomogeneousL2NormErrorMetric<2>) and fixed-size
// points the errors are computed from copies laid out for vector instructions, made once per
// call, with the metric's own arithmetic (so the same values); any other metric is called
// pair by pair. Neither allocates in the loop over the pairs.
//
// RANSACErr (a vw::Exception; declared here, in vw::math and vw) for containers of
// different lengths, empty ones, fewer pairs than the minimal sample, or when no sample
// reaches that many inliers. ArgumentErr for a threshold that is not a positive number, a
// confidence outside (0, 1) or a maximum below 1.
#ifndef VW_MATH_RANSAC_H
#define VW_MATH_RANSAC_H

#include <vw/Core/Exception.h>
#include <vw/FundamentalTypes.h>
#include <vw/Math/Geometry.h>
#include <vw/Math/Matrix.h>
#include <vw/Math/Vector.h>

#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>
#include <random>
#include <ranges>
#include <type_traits>
#include <unordered_set>
#include <utility>
#include <vector>

namespace vw::math {

VW_DEFINE_EXCEPTION(RANSACErr, Exception);  ///< RANSAC found no fit, or its input is unusable

/// What RandomSampleConsensus::run found.
struct RANSACResult {
  Matrix<double> H;          ///< the transform (3x3 for the functors of Geometry.h)
  std::vector<int> inliers;  ///< indices of the pairs within the threshold of H, ascending
  int iterations = 0;        ///< minimal samples drawn
};

namespace detail {

/// Draws minimal samples of m distinct indices out of n, none twice: all C(n, m) of them in
/// lexicographic order when there are at most `budget`, else at random (RANSAC.cc).
class MinimalSampler {
public:
  MinimalSampler(std::size_t n, std::size_t m, uint64 seed, std::size_t budget);
  /// The next sample into idx (size m); false when every sample has been drawn.
  bool next(std::vector<std::size_t>& idx);
  bool exhaustive() const { return m_exhaustive; }

private:
  uint64 bounded(uint64 k);  // uniform in [0, k)
  std::size_t m_n, m_m;
  bool m_exhaustive, m_done = false;
  std::mt19937_64 m_rng;
  std::vector<std::size_t> m_perm;  // partial Fisher-Yates state, or the current combination
  std::vector<std::size_t> m_sorted;
  std::unordered_set<uint64> m_seen;
};

/// The smallest k with (1 - w^m)^k <= 1 - confidence, w = inliers / n, at most cap.
std::size_t adaptive_iterations(std::size_t inliers, std::size_t n, std::size_t m,
                                double confidence, std::size_t cap);

/// out[i] = HomogeneousL2NormErrorMetric<2> of H (row-major h) on pair i, from the columns
/// x1, y1, w1, x2 / w2, y2 / w2 of n pairs laid end to end in cols (RANSAC.cc, vectorized).
void homogeneous_errors_2d(double const* h, double const* cols, std::size_t n, double* out);

/// The number of e[i] < threshold (strictly) among n (RANSAC.cc, vectorized), and the sum
/// of those e[i] (needed only when a sample ties with or beats the best so far).
std::size_t count_inliers(double const* e, std::size_t n, double threshold);
double inlier_error_sum(double const* e, std::size_t n, double threshold);

template <class C> using point_t = std::remove_cvref_t<std::ranges::range_value_t<C>>;

/// The errors of every pair under H, by calling the metric.
template <class ErrT, class ContainerT> class PairErrors {
public:
  PairErrors(ErrT const& err, ContainerT const& p1, ContainerT const& p2)
      : m_err(err), m_p1(p1), m_p2(p2) {}
  void operator()(Matrix<double> const& H, double* out) const {
    std::size_t const n = std::ranges::size(m_p1);
    auto const b1 = std::ranges::begin(m_p1);
    auto const b2 = std::ranges::begin(m_p2);
    for (std::size_t i = 0; i < n; ++i) out[i] = double(m_err(H, b1[i], b2[i]));
  }

private:
  ErrT const& m_err;
  ContainerT const& m_p1;
  ContainerT const& m_p2;
};

/// HomogeneousL2NormErrorMetric<2> on fixed-size points: p1 as columns x, y, w and p2
/// divided by its w, once; then the same arithmetic as the metric, in a loop without
/// branches that the compiler vectorizes.
template <class ContainerT> class HomogeneousPairErrors2 {
public:
  HomogeneousPairErrors2(HomogeneousL2NormErrorMetric<2> const& err, ContainerT const& p1,
                         ContainerT const& p2)
      : m_err(err), m_p1(p1), m_p2(p2) {
    std::size_t const n = std::ranges::size(p1);
    m_cols.resize(5 * n);
    double* x = m_cols.data();
    auto const b1 = std::ranges::begin(p1);
    auto const b2 = std::ranges::begin(p2);
    for (std::size_t i = 0; i < n; ++i) {
      auto const& a = b1[i];
      auto const& b = b2[i];
      double const w2 = b.size() == 3 ? double(b(2)) : 1.0;
      x[i] = double(a(0)), x[n + i] = double(a(1)), x[2 * n + i] = a.size() == 3 ? double(a(2)) : 1.0;
      x[3 * n + i] = double(b(0)) / w2, x[4 * n + i] = double(b(1)) / w2;
    }
  }
  void operator()(Matrix<double> const& H, double* __restrict out) const {
    std::size_t const n = std::ranges::size(m_p1);
    if (H.rows() != 3 || H.cols() != 3) {  // the metric's own error message
      PairErrors<HomogeneousL2NormErrorMetric<2>, ContainerT>(m_err, m_p1, m_p2)(H, out);
      return;
    }
    double const h[9] = {H(0, 0), H(0, 1), H(0, 2), H(1, 0), H(1, 1), H(1, 2), H(2, 0), H(2, 1), H(2, 2)};
    homogeneous_errors_2d(h, m_cols.data(), n, out);
  }

private:
  HomogeneousL2NormErrorMetric<2> const& m_err;
  ContainerT const& m_p1;
  ContainerT const& m_p2;
  std::vector<double> m_cols;
};

template <class ErrT, class ContainerT>
auto make_pair_errors(ErrT const& err, ContainerT const& p1, ContainerT const& p2) {
  using P = point_t<ContainerT>;
  constexpr std::size_t N = static_size_v<P>;
  if constexpr (std::is_same_v<ErrT, HomogeneousL2NormErrorMetric<2>> && (N == 2 || N == 3))
    return HomogeneousPairErrors2<ContainerT>(err, p1, p2);
  else
    return PairErrors<ErrT, ContainerT>(err, p1, p2);
}

} // namespace detail

template <class FittingFuncT, class ErrorFuncT> class RandomSampleConsensus {
public:
  static constexpr uint64 default_seed = 0x5eed'2007'0000'0001ull;

  /// ArgumentErr unless inlier_threshold is a positive number.
  RandomSampleConsensus(FittingFuncT const& fitting_func, ErrorFuncT const& error_func,
                        double inlier_threshold)
      : m_fit(fitting_func), m_err(error_func), m_threshold(inlier_threshold) {
    if (!(inlier_threshold > 0) || !std::isfinite(inlier_threshold))
      vw_throw(ArgumentErr() << "RandomSampleConsensus: the inlier threshold must be a positive"
                             << " number, got " << inlier_threshold);
  }

  double inlier_threshold() const { return m_threshold; }
  uint64 seed() const { return m_seed; }
  void set_seed(uint64 seed) { m_seed = seed; }
  double confidence() const { return m_confidence; }
  /// For the adaptive stop; ArgumentErr outside (0, 1).
  void set_confidence(double confidence) {
    if (!(confidence > 0 && confidence < 1))
      vw_throw(ArgumentErr() << "RandomSampleConsensus: the confidence must be in (0, 1), got "
                             << confidence);
    m_confidence = confidence;
  }
  int max_iterations() const { return m_max_iterations; }
  /// The most samples the adaptive stop draws; ArgumentErr below 1.
  void set_max_iterations(int n) {
    if (n < 1)
      vw_throw(ArgumentErr() << "RandomSampleConsensus: the maximum number of iterations must"
                             << " be at least 1, got " << n);
    m_max_iterations = n;
  }

  /// The transform fitted to the inliers (see the top of the file).
  template <class ContainerT>
  Matrix<double> operator()(ContainerT const& p1, ContainerT const& p2, int iterations = 0) const {
    return run(p1, p2, iterations).H;
  }

  /// operator() with its inliers and the number of samples drawn.
  template <class ContainerT>
  RANSACResult run(ContainerT const& p1, ContainerT const& p2, int iterations = 0) const;

  /// The indices of the pairs with err(H, p1[i], p2[i]) < threshold, ascending.
  template <class ContainerT>
  std::vector<int> inlier_indices(Matrix<double> const& H, ContainerT const& p1,
                                  ContainerT const& p2) const {
    check_sizes(p1, p2);
    std::vector<double> e(std::ranges::size(p1));
    detail::make_pair_errors(m_err, p1, p2)(H, e.data());
    return below_threshold(e);
  }

  /// The inlier pairs themselves, in order, into in1 and in2 (replacing their contents).
  template <class ContainerT>
  void inliers(Matrix<double> const& H, ContainerT const& p1, ContainerT const& p2,
               ContainerT& in1, ContainerT& in2) const {
    gather(inlier_indices(H, p1, p2), p1, p2, in1, in2);
  }

private:
  template <class ContainerT> void check_sizes(ContainerT const& p1, ContainerT const& p2) const {
    std::size_t const n1 = std::ranges::size(p1), n2 = std::ranges::size(p2);
    if (n1 != n2)
      vw_throw(RANSACErr() << "RANSAC: the two point sets differ in size (" << n1 << " and "
                           << n2 << ")");
  }

  std::vector<int> below_threshold(std::vector<double> const& e) const {
    std::vector<int> idx;
    for (std::size_t i = 0; i < e.size(); ++i)
      if (e[i] < m_threshold) idx.push_back(int(i));
    return idx;
  }

  template <class Indices, class ContainerT>
  static void gather(Indices const& idx, ContainerT const& p1, ContainerT const& p2,
                     ContainerT& in1, ContainerT& in2) {
    in1.resize(std::size(idx));
    in2.resize(std::size(idx));
    auto const b1 = std::ranges::begin(p1);
    auto const b2 = std::ranges::begin(p2);
    std::size_t k = 0;
    for (auto i : idx) {
      in1[k] = b1[i];
      in2[k] = b2[i];
      ++k;
    }
  }

  template <class ContainerT>
  Matrix<double> refit(ContainerT const& in1, ContainerT const& in2, Matrix<double> const& seed) const {
    if constexpr (requires { m_fit(in1, in2, seed); })
      return Matrix<double>(m_fit(in1, in2, seed));
    else
      return Matrix<double>(m_fit(in1, in2));
  }

  FittingFuncT m_fit;
  ErrorFuncT m_err;
  double m_threshold;
  uint64 m_seed = default_seed;
  double m_confidence = 0.999;
  int m_max_iterations = 10000;
};

template <class FittingFuncT, class ErrorFuncT>
template <class ContainerT>
RANSACResult RandomSampleConsensus<FittingFuncT, ErrorFuncT>::run(ContainerT const& p1,
                                                                   ContainerT const& p2,
                                                                   int iterations) const {
  check_sizes(p1, p2);
  std::size_t const n = std::ranges::size(p1);
  if (n == 0) vw_throw(RANSACErr() << "RANSAC: no point pairs to fit");
  if (iterations < 0)
    vw_throw(ArgumentErr() << "RANSAC: the number of iterations must be >= 0, got " << iterations);
  std::size_t const m = m_fit.min_elements_needed_for_fit(*std::ranges::begin(p1));
  if (n < m)
    vw_throw(RANSACErr() << "RANSAC: " << n << " point pairs, fewer than the " << m
                         << " a minimal fit needs");

  auto const errors = detail::make_pair_errors(m_err, p1, p2);
  std::vector<double> e(n);
  // The errors of H into e, and the number of inliers.
  auto score = [&](Matrix<double> const& H) {
    errors(H, e.data());
    return detail::count_inliers(e.data(), n, m_threshold);
  };

  bool const adaptive = iterations == 0;
  std::size_t const budget = adaptive ? std::size_t(m_max_iterations) : std::size_t(iterations);
  detail::MinimalSampler sampler(n, m, m_seed, budget);
  std::vector<std::size_t> idx;
  ContainerT s1, s2;
  Matrix<double> best;
  std::size_t best_count = 0, needed = budget, drawn = 0;
  double best_sum = 0;
  auto const b1 = std::ranges::begin(p1);
  auto const b2 = std::ranges::begin(p2);
  s1.resize(m);
  s2.resize(m);
  while (drawn < needed && sampler.next(idx)) {
    ++drawn;
    for (std::size_t k = 0; k < m; ++k) s1[k] = b1[idx[k]], s2[k] = b2[idx[k]];
    Matrix<double> H;
    try {
      H = m_fit(s1, s2);
    } catch (MathErr const&) {
      continue;  // a degenerate sample
    }
    std::size_t const count = score(H);
    if (count < best_count || count == 0) continue;
    double const sum = detail::inlier_error_sum(e.data(), n, m_threshold);
    if (count == best_count && !(sum < best_sum)) continue;
    best = std::move(H);
    best_count = count, best_sum = sum;
    if (adaptive && !sampler.exhaustive())
      needed = detail::adaptive_iterations(best_count, n, m, m_confidence, budget);
  }
  if (best_count < m)
    vw_throw(RANSACErr() << "RANSAC: no fit reached the minimum of " << m << " inliers (the best of "
                         << drawn << " samples had " << best_count << " of " << n
                         << " pairs within the threshold " << m_threshold << ")");

  // Refit on the inliers while they grow.
  score(best);
  std::vector<int> inl = below_threshold(e);
  ContainerT in1, in2;
  for (int round = 0; round < 10; ++round) {
    gather(inl, p1, p2, in1, in2);
    Matrix<double> H;
    try {
      H = refit(in1, in2, best);
    } catch (MathErr const&) {
      break;
    }
    std::size_t const count = score(H);
    if (count < best_count) break;
    bool const grew = count > best_count;
    best = std::move(H);
    best_count = count;
    inl = below_threshold(e);
    if (!grew) break;
  }
  return RANSACResult{std::move(best), std::move(inl), int(drawn)};
}

/// RandomSampleConsensus(fit, err, inlier_threshold)(p1, p2) in one call.
template <class ContainerT, class FittingFuncT, class ErrorFuncT>
Matrix<double> ransac(ContainerT const& p1, ContainerT const& p2, FittingFuncT const& fitting_func,
                      ErrorFuncT const& error_func, double inlier_threshold = 50) {
  return RandomSampleConsensus<FittingFuncT, ErrorFuncT>(fitting_func, error_func,
                                                         inlier_threshold)(p1, p2);
}

} // namespace vw::math

namespace vw {
using math::RANSACErr;
using math::RandomSampleConsensus;
} // namespace vw

#endif // VW_MATH_RANSAC_H
