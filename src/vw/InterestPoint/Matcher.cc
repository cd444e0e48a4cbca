// The matchers of Matcher.h. Each search (KD-tree, brute-force kernel, or every allowed pair)
// yields candidates for a query's two nearest neighbours; the candidates are then ranked by
// their exact distance (double, one summation order), equal distances by index, so the two
// searches agree and the result does not depend on the thread count.
#include <vw/InterestPoint/Matcher.h>
#include <vw/InterestPoint/detail/NearestTwo.h>

#include <vw/Core/Exception.h>
#include <vw/Core/ThreadPool.h>
#include <vw/Math/KDTree.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <tuple>

namespace vw::ip {

bool ScaleOrientationConstraint::operator()(InterestPoint const& p1, InterestPoint const& p2) const {
  double const ratio = double(p2.scale) / double(p1.scale);
  double const turn = std::remainder(double(p2.orientation) - double(p1.orientation), 2 * std::numbers::pi);
  return ratio >= scale_ratio_min && ratio <= scale_ratio_max && turn >= ori_diff_min && turn <= ori_diff_max;
}

bool PositionConstraint::operator()(InterestPoint const& p1, InterestPoint const& p2) const {
  return std::hypot(double(p2.x) - double(p1.x) - offset[0], double(p2.y) - double(p1.y) - offset[1]) <= max_distance;
}

namespace {

template <class Points> void remove_duplicate_pairs(Points& m1, Points& m2) {
  if (m1.size() != m2.size())
    vw_throw(ArgumentErr() << "remove_duplicates: the lists of matched points differ in length (" << m1.size()
                           << " and " << m2.size() << ")");
  // Positions compared by value (+0 and -0 alike) through their bits, so NaN cannot break the set.
  auto const bits = [](float v) { return std::bit_cast<uint32_t>(v == 0.0f ? 0.0f : v); };
  std::set<std::tuple<uint32_t, uint32_t, uint32_t, uint32_t>> seen;
  Points out1, out2;
  auto a = m1.begin();
  auto b = m2.begin();
  for (; a != m1.end(); ++a, ++b)
    if (seen.emplace(bits(a->x), bits(a->y), bits(b->x), bits(b->y)).second)
      out1.push_back(std::move(*a)), out2.push_back(std::move(*b));
  m1 = std::move(out1), m2 = std::move(out2);
}

constexpr double infinity = std::numeric_limits<double>::infinity();

/// The two nearest so far: distances, and indices (-1: none yet). Equal distances rank by index.
struct NearestTwo {
  int64_t j1 = -1, j2 = -1;
  double d1 = infinity, d2 = infinity;
  void consider(int64_t j, double d) {
    if (j1 < 0 || d < d1 || (d == d1 && j < j1)) {
      j2 = j1, d2 = d1, j1 = j, d1 = d;
    } else if (j2 < 0 || d < d2 || (d == d2 && j < j2)) {
      j2 = j, d2 = d;
    }
  }
};

double exact_distance(float const* a, float const* b, std::size_t dims) {
  double sum = 0;
  for (std::size_t k = 0; k < dims; ++k) {
    double const diff = double(a[k]) - double(b[k]);
    sum += diff * diff;
  }
  return std::sqrt(sum);
}

/// The descriptors, row-major, and their common length (ArgumentErr when they differ).
std::vector<float> flatten(std::vector<InterestPoint const*> const& points, std::size_t dims) {
  std::vector<float> flat(points.size() * dims);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i]->size() != dims)
      vw_throw(ArgumentErr() << "InterestPointMatcher: descriptors differ in length (" << dims << " and "
                             << points[i]->size() << " values)");
    std::copy(points[i]->begin(), points[i]->end(), flat.begin() + std::ptrdiff_t(i * dims));
  }
  return flat;
}

/// A query set against a train set: for each query (a subset of the query list, by index),
/// the two nearest allowed train points.
class Search {
public:
  Search(std::vector<InterestPoint const*> const& query, std::vector<InterestPoint const*> const& train,
         std::size_t dims, detail::PairFilter const* filter, bool reversed)
    : m_query(query), m_train(train), m_dims(dims), m_filter(filter), m_reversed(reversed),
      m_qflat(flatten(query, dims)), m_tflat(flatten(train, dims)) {}

  bool allowed(std::size_t q, std::size_t t) const {
    if (!m_filter) return true;
    return m_reversed ? (*m_filter)(*m_train[t], *m_query[q]) : (*m_filter)(*m_query[q], *m_train[t]);
  }
  double distance(std::size_t q, std::size_t t) const {
    return exact_distance(m_qflat.data() + q * m_dims, m_tflat.data() + t * m_dims, m_dims);
  }

  /// Fills out[k] for the queries which[k], in blocks run in parallel.
  void run(std::vector<std::size_t> const& which, bool kdtree, std::vector<NearestTwo>& out, int threads,
           ProgressCallback const& progress) const {
    out.assign(which.size(), NearestTwo());
    if (m_train.empty() || which.empty()) return progress.report_finished();
    std::size_t constexpr block = 64;
    std::size_t const blocks = (which.size() + block - 1) / block;
    auto const range = [&](std::size_t b) { return std::pair(b * block, std::min(which.size(), (b + 1) * block)); };
    if (kdtree) {
      // Leaves of 32: in 128 dimensions the exact search visits most leaves, and larger ones
      // cost less to walk (a quarter off the time of nanoflann's 10 at graf scale).
      math::KDTreeIndex<float> const tree(m_dims, m_tflat, 32);
      parallel_for(blocks, [&](std::size_t b) {
        auto const [lo, hi] = range(b);
        std::vector<std::size_t> index;
        std::vector<float> dist;
        for (std::size_t k = lo; k < hi; ++k) out[k] = nearest_kdtree(tree, which[k], index, dist);
      }, progress, threads);
    } else if (!m_filter) {
      detail::NearestTwoTrain const train(m_tflat.data(), m_train.size(), m_dims);
      parallel_for(blocks, [&](std::size_t b) {
        auto const [lo, hi] = range(b);
        std::vector<float> queries((hi - lo) * m_dims);
        for (std::size_t k = lo; k < hi; ++k)
          std::copy_n(m_qflat.data() + which[k] * m_dims, m_dims, queries.data() + (k - lo) * m_dims);
        std::size_t const nc = train.candidates;
        std::vector<int32_t> cand((hi - lo) * nc);
        std::vector<float> approx((hi - lo) * nc), qnorm(hi - lo);
        train.find(queries.data(), hi - lo, cand.data(), approx.data(), qnorm.data());
        for (std::size_t k = lo; k < hi; ++k) {
          int32_t const* c = cand.data() + (k - lo) * nc;
          float const* a = approx.data() + (k - lo) * nc;
          // Only the candidates the float distances cannot tell from the two nearest get
          // their exact distance: those within a bound of float's error of the second
          // smallest (|q|^2 + |t|^2 - 2 q.t, each of dims steps losing at most about 2^-24 of
          // |q|^2 + |t|^2; the bound allows four times that).
          float first = std::numeric_limits<float>::infinity(), second = first;
          for (std::size_t i = 0; i < nc; ++i)
            if (a[i] < first) second = first, first = a[i];
            else if (a[i] < second) second = a[i];
          float const keep = second + float(m_dims + 16) * 2.4e-7f * (qnorm[k - lo] + train.max_norm()) + 1e-30f;
          for (std::size_t i = 0; i < nc; ++i)
            if (c[i] >= 0 && (a[i] <= keep || !(second < std::numeric_limits<float>::infinity())))
              out[k].consider(c[i], distance(which[k], std::size_t(c[i])));
        }
      }, progress, threads);
    } else {
      parallel_for(blocks, [&](std::size_t b) {
        auto const [lo, hi] = range(b);
        for (std::size_t k = lo; k < hi; ++k)
          for (std::size_t t = 0; t < m_train.size(); ++t)
            if (allowed(which[k], t)) out[k].consider(int64_t(t), distance(which[k], t));
      }, progress, threads);
    }
  }

private:
  // The k nearest by the tree's float distances hold the two nearest allowed ones as long as
  // two of them are allowed: k grows until they are (or it covers every point). Three, not
  // two, without a constraint, so that a near tie between the 2nd and 3rd in float is ranked
  // by the exact distance.
  NearestTwo nearest_kdtree(math::KDTreeIndex<float> const& tree, std::size_t q, std::vector<std::size_t>& index,
                            std::vector<float>& dist) const {
    std::size_t k = std::min<std::size_t>(m_filter ? 8 : 3, tree.size());
    for (;;) {
      index.resize(k), dist.resize(k);
      std::size_t const found = tree.knn_search(m_qflat.data() + q * m_dims, k, index.data(), dist.data());
      NearestTwo best;
      std::size_t allowed_count = 0;
      for (std::size_t i = 0; i < found; ++i)
        if (allowed(q, index[i])) best.consider(int64_t(index[i]), distance(q, index[i])), ++allowed_count;
      if (allowed_count >= 2 || k >= tree.size()) return best;
      k = std::min(tree.size(), k * 4);
    }
  }

  std::vector<InterestPoint const*> const& m_query;
  std::vector<InterestPoint const*> const& m_train;
  std::size_t m_dims;
  detail::PairFilter const* m_filter;
  bool m_reversed;
  std::vector<float> m_qflat, m_tflat;
};

/// Lowe's test on one query's neighbours: the nearest, when clearly nearer than the second.
int64_t ratio_test(NearestTwo const& n, double threshold) {
  return n.j1 >= 0 && n.j2 >= 0 && n.d1 < threshold * n.d2 ? n.j1 : -1;
}

std::vector<std::size_t> all_indices(std::size_t n) {
  std::vector<std::size_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = i;
  return v;
}

/// Forward matches, then (bidirectional) the reverse search from each matched point of ip2,
/// keeping the pairs it confirms. search_fn(from, to, which, reversed, out, progress).
template <class SearchFn>
MatchIndices match_both_ways(std::size_t n1, std::size_t n2, detail::MatchSettings const& s, SearchFn search_fn,
                             ProgressCallback const& progress) {
  MatchIndices pairs;
  if (n1 == 0 || n2 == 0) {
    progress.report_finished();
    return pairs;
  }
  std::vector<NearestTwo> forward;
  {
    SubProgressCallback sub(progress, 0.0, s.bidirectional ? 0.5 : 1.0);
    search_fn(false, all_indices(n1), forward, sub);
  }
  std::vector<int64_t> match(n1, -1);
  std::vector<char> needed(n2, 0);
  for (std::size_t i = 0; i < n1; ++i)
    if ((match[i] = ratio_test(forward[i], s.threshold)) >= 0) needed[std::size_t(match[i])] = 1;
  if (s.bidirectional) {
    std::vector<std::size_t> which;
    for (std::size_t j = 0; j < n2; ++j)
      if (needed[j]) which.push_back(j);
    std::vector<NearestTwo> backward;
    SubProgressCallback sub(progress, 0.5, 1.0);
    search_fn(true, which, backward, sub);
    std::vector<int64_t> back(n2, -1);
    for (std::size_t k = 0; k < which.size(); ++k) back[which[k]] = ratio_test(backward[k], s.threshold);
    for (std::size_t i = 0; i < n1; ++i)
      if (match[i] >= 0 && back[std::size_t(match[i])] != int64_t(i)) match[i] = -1;
  }
  for (std::size_t i = 0; i < n1; ++i)
    if (match[i] >= 0) pairs.emplace_back(i, std::size_t(match[i]));
  progress.report_finished();
  return pairs;
}

std::size_t common_length(std::vector<InterestPoint const*> const& ip1, std::vector<InterestPoint const*> const& ip2) {
  return !ip1.empty() ? ip1.front()->size() : !ip2.empty() ? ip2.front()->size() : 0;
}

} // namespace

void remove_duplicates(std::vector<InterestPoint>& m1, std::vector<InterestPoint>& m2) {
  remove_duplicate_pairs(m1, m2);
}
void remove_duplicates(InterestPointList& m1, InterestPointList& m2) { remove_duplicate_pairs(m1, m2); }

namespace detail {

MatchIndices match_l2(std::vector<InterestPoint const*> const& ip1, std::vector<InterestPoint const*> const& ip2,
                      MatchSettings const& settings, PairFilter const* filter, ProgressCallback const& progress) {
  std::size_t const dims = common_length(ip1, ip2);
  if (dims == 0 && !ip1.empty() && !ip2.empty())
    vw_throw(ArgumentErr() << "InterestPointMatcher: the interest points have no descriptors");
  std::optional<Search> forward, backward;
  forward.emplace(ip1, ip2, dims, filter, false);
  auto const search = [&](bool reversed, std::vector<std::size_t> const& which, std::vector<NearestTwo>& out,
                          ProgressCallback const& sub) {
    if (reversed && !backward) backward.emplace(ip2, ip1, dims, filter, true);
    (reversed ? *backward : *forward).run(which, settings.kdtree, out, settings.num_threads, sub);
  };
  return match_both_ways(ip1.size(), ip2.size(), settings, search, progress);
}

MatchIndices match_generic(std::vector<InterestPoint const*> const& ip1, std::vector<InterestPoint const*> const& ip2,
                           MatchSettings const& settings, PairFilter const& filter,
                           std::function<double(InterestPoint const&, InterestPoint const&)> const& metric,
                           ProgressCallback const& progress) {
  auto const search = [&](bool reversed, std::vector<std::size_t> const& which, std::vector<NearestTwo>& out,
                          ProgressCallback const& sub) {
    auto const& query = reversed ? ip2 : ip1;
    auto const& train = reversed ? ip1 : ip2;
    out.assign(which.size(), NearestTwo());
    parallel_for(which.size(), [&](std::size_t k) {
      InterestPoint const& q = *query[which[k]];
      for (std::size_t t = 0; t < train.size(); ++t)
        if (reversed ? filter(*train[t], q) : filter(q, *train[t]))
          out[k].consider(int64_t(t), reversed ? metric(*train[t], q) : metric(q, *train[t]));
    }, sub, settings.num_threads);
  };
  return match_both_ways(ip1.size(), ip2.size(), settings, search, progress);
}

} // namespace detail

} // namespace vw::ip
