// KDTreeIndex on nanoflann's KDTreeSingleIndexAdaptor (see KDTree.h).
#include <vw/Math/KDTree.h>

#include <vw/Core/Exception.h>

#include <cmath>

// Equal distances come out by increasing index, whatever order the tree visits them in, so
// the tree and a brute-force search agree on ties.
#define NANOFLANN_FIRST_MATCH
#include <nanoflann.hpp>

namespace vw::math {

template <class T> struct KDTreeIndex<T>::Impl {
  // nanoflann's view of the points.
  struct Source {
    std::vector<T> data;
    std::size_t dims;
    std::size_t kdtree_get_point_count() const { return data.size() / dims; }
    T kdtree_get_pt(std::size_t i, std::size_t d) const { return data[i * dims + d]; }
    template <class BBox> bool kdtree_get_bbox(BBox&) const { return false; }
  };
  using Metric = nanoflann::L2_Adaptor<T, Source, T, std::size_t>;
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
  std::size_t const found = m_impl->tree.knnSearch(query, k, indices, distances);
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
