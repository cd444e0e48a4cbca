// Exact k-nearest-neighbour search in any number of dimensions (Euclidean distance), on a
// KD-tree built once over a set of points. The tree is nanoflann's (libnanoflann-dev),
// hidden behind KDTreeIndex, so this header needs nothing beyond the standard library.
//
//   std::vector<vw::Vector<float>> rows = ...;              // or std::vector<InterestPoint>
//   vw::math::KDTree tree(128, rows);
//   std::vector<std::size_t> index; std::vector<float> dist;
//   tree.knn_search(query, 2, index, dist);                  // the two nearest rows
#ifndef VW_MATH_KDTREE_H
#define VW_MATH_KDTREE_H

#include <cstddef>
#include <iterator>
#include <memory>
#include <type_traits>
#include <vector>

namespace vw::math {

/// The tree over n points stored row-major (n x dims values of T, T float or double).
/// Queries are exact (no approximation) and may run from several threads at once.
template <class T> class KDTreeIndex {
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, double>, "KDTreeIndex holds float or double");

public:
  /// Builds the tree over `points` (n * dims values; ArgumentErr when dims is 0 or the size is
  /// not a multiple of it). leaf_size: the most points a leaf holds.
  KDTreeIndex(std::size_t dims, std::vector<T> points, std::size_t leaf_size = 10);
  ~KDTreeIndex();
  KDTreeIndex(KDTreeIndex&&) noexcept;
  KDTreeIndex& operator=(KDTreeIndex&&) noexcept;

  std::size_t size() const { return m_size; }
  std::size_t dims() const { return m_dims; }
  /// The i-th point's coordinates.
  T const* point(std::size_t i) const;

  /// The min(k, size()) points nearest to query[0, dims): their indices and Euclidean
  /// distances (not squared), nearest first, equal distances by increasing index. Returns
  /// how many were found.
  std::size_t knn_search(T const* query, std::size_t k, std::size_t* indices, T* distances) const;

private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
  std::size_t m_dims = 0, m_size = 0;
};

extern template class KDTreeIndex<float>;
extern template class KDTreeIndex<double>;

namespace detail {
template <class Row> using kdtree_row_value_t = std::remove_cvref_t<decltype(*std::begin(std::declval<Row const&>()))>;
template <class Container> using kdtree_value_t =
    std::conditional_t<std::is_same_v<kdtree_row_value_t<typename Container::value_type>, double>, double, float>;
} // namespace detail

/// A KD-tree over a container of rows (anything with begin()/end() over `dims` numbers:
/// Vector<float>, std::vector<double>, an InterestPoint's descriptor). The rows are copied,
/// so the container need not outlive the tree. Coordinates are double when the rows hold
/// double, else float.
template <class Container> class KDTree {
public:
  using value_type = detail::kdtree_value_t<Container>;

  /// ArgumentErr when a row's length is not `dims`.
  KDTree(std::size_t dims, Container const& rows, std::size_t leaf_size = 10)
    : m_index(dims, flatten(dims, rows), leaf_size) {}

  std::size_t size() const { return m_index.size(); }
  std::size_t dims() const { return m_index.dims(); }

  /// The k nearest rows to `query` (a row of dims numbers): indices into the container and
  /// Euclidean distances, nearest first. Returns how many were found (min(k, size())).
  template <class Row>
  std::size_t knn_search(Row const& query, std::size_t k, std::vector<std::size_t>& indices,
                         std::vector<value_type>& distances) const {
    std::vector<value_type> q;
    q.reserve(dims());
    for (auto const& v : query) q.push_back(value_type(v));
    check_length(q.size(), dims());
    indices.resize(k), distances.resize(k);
    std::size_t const found = m_index.knn_search(q.data(), k, indices.data(), distances.data());
    indices.resize(found), distances.resize(found);
    return found;
  }

  KDTreeIndex<value_type> const& index() const { return m_index; }

private:
  static void check_length(std::size_t got, std::size_t dims);  // ArgumentErr when they differ

  static std::vector<value_type> flatten(std::size_t dims, Container const& rows) {
    std::vector<value_type> flat;
    flat.reserve(dims * std::size(rows));
    for (auto const& row : rows) {
      std::size_t n = 0;
      for (auto const& v : row) flat.push_back(value_type(v)), ++n;
      check_length(n, dims);
    }
    return flat;
  }

  KDTreeIndex<value_type> m_index;
};

namespace detail {
/// ArgumentErr "KDTree: a row has <got> values, the tree <dims>".
[[noreturn]] void kdtree_bad_row(std::size_t got, std::size_t dims);
} // namespace detail

template <class Container> void KDTree<Container>::check_length(std::size_t got, std::size_t dims) {
  if (got != dims) detail::kdtree_bad_row(got, dims);
}

} // namespace vw::math

#endif // VW_MATH_KDTREE_H
