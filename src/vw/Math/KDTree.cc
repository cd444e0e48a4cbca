// KDTreeIndex on nanoflann's KDTreeSingleIndexAdaptor (see KDTree.h).
#include <vw/Math/KDTree.h>

#include <vw/Core/Exception.h>
#include <vw/Core/detail/TargetClones.h>

#include <cmath>
#include <limits>

#include <nanoflann.hpp>

namespace vw::math {

namespace {

// nanoflann's own L2 metric sums the squares into one scalar, a chain the compiler may not
// reorder into vector operations. These keep 16 partial sums, which it vectorizes as is; on
// x86-64 with GCC they are also compiled for AVX2 and chosen at load time (the library is
// built for the baseline). In 128 dimensions the exact search spends its time here.

template <class T> inline T squared_distance_t(T const* a, T const* b, std::size_t n) {
  T acc[16] = {};
  std::size_t i = 0;
  for (; i + 16 <= n; i += 16)
    for (int j = 0; j < 16; ++j) {
      T const d = a[i + j] - b[i + j];
      acc[j] += d * d;
    }
  T sum = 0;
  for (; i < n; ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  for (int j = 0; j < 16; ++j) sum += acc[j];
  return sum;
}
VW_TARGET_CLONES float squared_distance(float const* a, float const* b, std::size_t n) {
  return squared_distance_t(a, b, n);
}
VW_TARGET_CLONES double squared_distance(double const* a, double const* b, std::size_t n) {
  return squared_distance_t(a, b, n);
}

/// nanoflann's metric interface on squared_distance.
template <class T, class Source> struct VectorL2 {
  using ElementType = T;
  using DistanceType = T;
  Source const& source;
  explicit VectorL2(Source const& s) : source(s) {}
  T evalMetric(T const* a, std::size_t b, std::size_t size, T = -1) const {
    return squared_distance(a, source.row(b), size);
  }
  template <class U, class V> T accum_dist(U a, V b, std::size_t) const { return (a - b) * (a - b); }
};

/// nanoflann's k-nearest result set, ranking equal distances by index: a point as far as the
/// current k-th but of a lower index replaces it. So the result does not depend on the order
/// the tree visits the points in, and a brute-force search gives the same.
template <class D> class TieBreakingKnn {
public:
  TieBreakingKnn(std::size_t capacity, std::size_t* indices, D* dists)
    : m_indices(indices), m_dists(dists), m_capacity(capacity) {}
  std::size_t size() const { return m_count; }
  bool full() const { return m_count == m_capacity; }
  // The tree skips a point unless its distance is below this (strictly): just above the k-th
  // distance, so a tie with it still comes to addPoint.
  D worstDist() const {
    return full() ? std::nextafter(m_dists[m_capacity - 1], std::numeric_limits<D>::infinity())
                  : std::numeric_limits<D>::max();
  }
  bool addPoint(D dist, std::size_t index) {
    auto const before = [&](std::size_t i) { return dist < m_dists[i] || (dist == m_dists[i] && index < m_indices[i]); };
    if (full() && !before(m_capacity - 1)) return true;
    std::size_t i = full() ? m_capacity - 1 : m_count++;
    for (; i > 0 && before(i - 1); --i) m_dists[i] = m_dists[i - 1], m_indices[i] = m_indices[i - 1];
    m_dists[i] = dist, m_indices[i] = index;
    return true;  // keep searching
  }

private:
  std::size_t* m_indices;
  D* m_dists;
  std::size_t m_capacity, m_count = 0;
};
} // namespace

template <class T> struct KDTreeIndex<T>::Impl {
  // nanoflann's view of the points.
  struct Source {
    std::vector<T> data;
    std::size_t dims;
    std::size_t kdtree_get_point_count() const { return data.size() / dims; }
    T kdtree_get_pt(std::size_t i, std::size_t d) const { return data[i * dims + d]; }
    T const* row(std::size_t i) const { return data.data() + i * dims; }
    template <class BBox> bool kdtree_get_bbox(BBox&) const { return false; }
  };
  using Metric = VectorL2<T, Source>;
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<Metric, Source, -1, std::size_t>;

  Impl(std::size_t dims, std::vector<T> points, std::size_t leaf_size)
    : source{std::move(points), dims},
      tree(int(dims), source, nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size)) {}

  Source source;
  Tree tree;  // refers to source: declared after it
};

template <class T>
KDTreeIndex<T>::KDTreeIndex(std::size_t dims, std::vector<T> points, std::size_t leaf_size) {
  if (dims == 0) vw_throw(ArgumentErr() << "KDTree: the points need at least one dimension");
  if (points.size() % dims != 0)
    vw_throw(ArgumentErr() << "KDTree: " << points.size() << " values are not whole points of " << dims
                           << " dimensions");
  m_dims = dims;
  m_size = points.size() / dims;
  m_impl = std::make_unique<Impl>(dims, std::move(points), leaf_size < 1 ? 1 : leaf_size);
}

template <class T> KDTreeIndex<T>::~KDTreeIndex() = default;
template <class T> KDTreeIndex<T>::KDTreeIndex(KDTreeIndex&&) noexcept = default;
template <class T> KDTreeIndex<T>& KDTreeIndex<T>::operator=(KDTreeIndex&&) noexcept = default;

template <class T> T const* KDTreeIndex<T>::point(std::size_t i) const {
  return m_impl->source.data.data() + i * m_dims;
}

template <class T>
std::size_t KDTreeIndex<T>::knn_search(T const* query, std::size_t k, std::size_t* indices, T* distances) const {
  if (k == 0 || m_size == 0) return 0;
  TieBreakingKnn<T> result(k, indices, distances);
  m_impl->tree.findNeighbors(result, query, nanoflann::SearchParams());
  std::size_t const found = result.size();
  for (std::size_t i = 0; i < found; ++i) distances[i] = std::sqrt(distances[i]);
  return found;
}

template class KDTreeIndex<float>;
template class KDTreeIndex<double>;

namespace detail {
void kdtree_bad_row(std::size_t got, std::size_t dims) {
  vw_throw(ArgumentErr() << "KDTree: a row has " << got << " values, the tree has " << dims << " dimensions");
}
} // namespace detail

} // namespace vw::math
