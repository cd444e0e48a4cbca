// Matching interest points between two images by their descriptors (the 2010 API the
// module notes give): for every point of the first list, its two nearest neighbours in the
// second; the nearest is a match when it is clearly nearer than the second (Lowe's ratio
// test, d1 < threshold * d2 on Euclidean distances, not their squares).
//
//   vw::ip::InterestPointMatcher<> matcher(0.8);           // KD-tree (nanoflann)
//   std::vector<vw::ip::InterestPoint> m1, m2;
//   matcher(ip1, ip2, m1, m2);                             // m1[k] matches m2[k]
//   vw::ip::remove_duplicates(m1, m2);
//
// InterestPointMatcherSimple finds the same neighbours by brute force (a SIMD distance
// kernel, the faster of the two for SIFT's 128-dimensional descriptors). Both run in
// parallel over the points of the first list and give the same output for any number of
// threads. A constraint limits which pairs may match at all: the neighbours are the two
// nearest among the allowed points.
#ifndef VW_INTERESTPOINT_MATCHER_H
#define VW_INTERESTPOINT_MATCHER_H

#include <vw/Core/Progress.h>
#include <vw/InterestPoint/InterestData.h>
#include <vw/Math/Vector.h>

#include <cmath>
#include <cstddef>
#include <functional>
#include <iterator>
#include <type_traits>
#include <utility>
#include <vector>

namespace vw::ip {

/// The Euclidean distance between two descriptors (InterestPoints or ranges of numbers of
/// equal length), computed in double. The ratio test compares these distances.
struct L2NormMetric {
  template <class A, class B> double operator()(A const& a, B const& b) const {
    double sum = 0;
    auto ib = std::begin(b);
    for (auto const& va : a) {
      double const diff = double(va) - double(*ib);
      sum += diff * diff;
      ++ib;
    }
    return std::sqrt(sum);
  }
};

/// Every pair may match.
struct NullConstraint {
  bool operator()(InterestPoint const&, InterestPoint const&) const { return true; }
};

/// A pair may match when p2.scale / p1.scale is in [scale_ratio_min, scale_ratio_max] and
/// p2.orientation - p1.orientation (wrapped to [-pi, pi]) is in [ori_diff_min, ori_diff_max]
/// radians: for images known to differ little in scale and rotation.
struct ScaleOrientationConstraint {
  double scale_ratio_min, scale_ratio_max, ori_diff_min, ori_diff_max;
  ScaleOrientationConstraint(double scale_ratio_min = 0.9, double scale_ratio_max = 1.1, double ori_diff_min = -0.1,
                             double ori_diff_max = 0.1)
    : scale_ratio_min(scale_ratio_min), scale_ratio_max(scale_ratio_max), ori_diff_min(ori_diff_min),
      ori_diff_max(ori_diff_max) {}
  bool operator()(InterestPoint const& p1, InterestPoint const& p2) const;
};

/// A pair may match when p2's position lies within max_distance pixels of p1's moved by
/// offset: for images already roughly aligned.
struct PositionConstraint {
  double max_distance;
  Vector2 offset;
  explicit PositionConstraint(double max_distance = 50, Vector2 offset = Vector2())
    : max_distance(max_distance), offset(offset) {}
  bool operator()(InterestPoint const& p1, InterestPoint const& p2) const;
};

/// Drops every pair (m1[k], m2[k]) whose two positions repeat an earlier pair's (points
/// detected twice, at one position with two orientations, match twice). Keeps the order.
void remove_duplicates(std::vector<InterestPoint>& m1, std::vector<InterestPoint>& m2);
void remove_duplicates(InterestPointList& m1, InterestPointList& m2);

/// (index in the first list, index in the second) of each match, by increasing first index.
using MatchIndices = std::vector<std::pair<std::size_t, std::size_t>>;

namespace detail {

struct MatchSettings {
  double threshold;
  bool bidirectional;
  bool kdtree;      // KD-tree, else the brute-force kernel
  int num_threads;  // 0: Thread::default_num_threads()
};
using PairFilter = std::function<bool(InterestPoint const&, InterestPoint const&)>;

/// The matching of Matcher.h on Euclidean distances. filter: nullptr for no constraint.
/// ArgumentErr when the descriptors are not all of one length.
MatchIndices match_l2(std::vector<InterestPoint const*> const& ip1, std::vector<InterestPoint const*> const& ip2,
                      MatchSettings const& settings, PairFilter const* filter, ProgressCallback const& progress);

/// The same for any other metric: every allowed pair's distance, metric(p1, p2).
MatchIndices match_generic(std::vector<InterestPoint const*> const& ip1, std::vector<InterestPoint const*> const& ip2,
                           MatchSettings const& settings, PairFilter const& filter,
                           std::function<double(InterestPoint const&, InterestPoint const&)> const& metric,
                           ProgressCallback const& progress);

template <class List> std::vector<InterestPoint const*> pointers(List const& list) {
  std::vector<InterestPoint const*> out;
  out.reserve(std::size(list));
  for (InterestPoint const& p : list) out.push_back(&p);
  return out;
}

/// Both matchers: KD selects the KD-tree.
template <class MetricT, class ConstraintT, bool KD> class BasicInterestPointMatcher {
public:
  explicit BasicInterestPointMatcher(double threshold = 0.5, MetricT metric = MetricT(),
                                     ConstraintT constraint = ConstraintT())
    : m_threshold(threshold), m_metric(std::move(metric)), m_constraint(std::move(constraint)) {}

  /// Matches ip1 against ip2 (std::vector or std::list of InterestPoint): matched1[k] and
  /// matched2[k] (cleared first) are the k-th match, in the order of ip1. bidirectional keeps
  /// only the matches that ip2 -> ip1 matching finds too.
  template <class ListT1, class ListT2, class MatchListT>
  void operator()(ListT1 const& ip1, ListT2 const& ip2, MatchListT& matched1, MatchListT& matched2,
                  bool bidirectional = false,
                  ProgressCallback const& progress = ProgressCallback::dummy_instance()) const {
    auto const p1 = pointers(ip1), p2 = pointers(ip2);
    MatchIndices const pairs = match(p1, p2, bidirectional, progress);
    matched1.clear(), matched2.clear();
    for (auto const& [i, j] : pairs) matched1.push_back(*p1[i]), matched2.push_back(*p2[j]);
  }

  /// The matches as index pairs (i into ip1, j into ip2).
  template <class ListT1, class ListT2>
  MatchIndices match_indices(ListT1 const& ip1, ListT2 const& ip2, bool bidirectional = false,
                             ProgressCallback const& progress = ProgressCallback::dummy_instance()) const {
    return match(pointers(ip1), pointers(ip2), bidirectional, progress);
  }

  double threshold() const { return m_threshold; }
  /// Threads to match with; 0 (the default) is Thread::default_num_threads().
  void set_num_threads(int threads) { m_threads = threads; }
  int num_threads() const { return m_threads; }

private:
  MatchIndices match(std::vector<InterestPoint const*> const& p1, std::vector<InterestPoint const*> const& p2,
                     bool bidirectional, ProgressCallback const& progress) const {
    MatchSettings const settings{m_threshold, bidirectional, KD, m_threads};
    PairFilter const filter = [this](InterestPoint const& a, InterestPoint const& b) { return m_constraint(a, b); };
    if constexpr (std::is_same_v<MetricT, L2NormMetric>) {
      bool const unconstrained = std::is_same_v<ConstraintT, NullConstraint>;
      return match_l2(p1, p2, settings, unconstrained ? nullptr : &filter, progress);
    } else {
      auto const metric = [this](InterestPoint const& a, InterestPoint const& b) { return double(m_metric(a, b)); };
      return match_generic(p1, p2, settings, filter, metric, progress);
    }
  }

  double m_threshold;
  MetricT m_metric;
  ConstraintT m_constraint;
  int m_threads = 0;
};

} // namespace detail

/// The matcher on a KD-tree of the second list's descriptors (nanoflann, exact search).
/// With a metric other than L2NormMetric it compares every pair instead.
template <class MetricT = L2NormMetric, class ConstraintT = NullConstraint>
class InterestPointMatcher : public detail::BasicInterestPointMatcher<MetricT, ConstraintT, true> {
  using Base = detail::BasicInterestPointMatcher<MetricT, ConstraintT, true>;

public:
  using Base::Base;
};

/// The brute-force matcher: the same matches, found by comparing every pair.
template <class MetricT = L2NormMetric, class ConstraintT = NullConstraint>
class InterestPointMatcherSimple : public detail::BasicInterestPointMatcher<MetricT, ConstraintT, false> {
  using Base = detail::BasicInterestPointMatcher<MetricT, ConstraintT, false>;

public:
  using Base::Base;
};

} // namespace vw::ip

#endif // VW_INTERESTPOINT_MATCHER_H
