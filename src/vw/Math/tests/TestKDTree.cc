// math::KDTree: exact k-nearest neighbours, checked against brute force on random data, and
// the handling of ties, small trees and bad rows.
#include <vw/Math/KDTree.h>
#include <vw/Math/Vector.h>

#include <vw/Core/Exception.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <random>
#include <vector>

using namespace vw;
using namespace vw::math;

namespace {

/// The k nearest by brute force: indices sorted by (distance, index), and the distances.
template <class Row, class Q>
std::vector<std::size_t> brute_knn(std::vector<Row> const& rows, Q const& q, std::size_t k, std::vector<double>& dist) {
  std::vector<double> all(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    double s = 0;
    for (std::size_t d = 0; d < q.size(); ++d) s += (double(rows[i][d]) - double(q[d])) * (double(rows[i][d]) - double(q[d]));
    all[i] = std::sqrt(s);
  }
  std::vector<std::size_t> idx(rows.size());
  std::iota(idx.begin(), idx.end(), std::size_t(0));
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return all[a] != all[b] ? all[a] < all[b] : a < b; });
  idx.resize(std::min(k, idx.size()));
  dist.clear();
  for (std::size_t i : idx) dist.push_back(all[i]);
  return idx;
}

} // namespace

TEST(KDTree, MatchesBruteForceOnRandomFloatData) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (std::size_t dims : {2u, 16u, 128u}) {
    SCOPED_TRACE(dims);
    std::vector<Vector<float>> rows(600, Vector<float>(dims));
    for (auto& r : rows)
      for (auto& v : r) v = u(rng);
    KDTree<std::vector<Vector<float>>> const tree(dims, rows);
    EXPECT_EQ(tree.size(), 600u);
    EXPECT_EQ(tree.dims(), dims);
    for (int t = 0; t < 50; ++t) {
      Vector<float> q(dims);
      for (auto& v : q) v = u(rng);
      std::vector<std::size_t> idx;
      std::vector<float> dist;
      ASSERT_EQ(tree.knn_search(q, 5, idx, dist), 5u);
      std::vector<double> expect_dist;
      auto const expect = brute_knn(rows, q, 5, expect_dist);
      EXPECT_EQ(idx, expect);
      for (int i = 0; i < 5; ++i) EXPECT_NEAR(dist[i], expect_dist[i], 1e-5 * expect_dist[i]);
    }
  }
}

TEST(KDTree, HoldsDoubleRowsAsDouble) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<std::vector<double>> rows(300, std::vector<double>(3));
  for (auto& r : rows)
    for (auto& v : r) v = n(rng);
  KDTree<std::vector<std::vector<double>>> const tree(3, rows);
  static_assert(std::is_same_v<decltype(tree)::value_type, double>);
  std::vector<double> const q{0.1, -0.2, 0.3};
  std::vector<std::size_t> idx;
  std::vector<double> dist, expect_dist;
  tree.knn_search(q, 10, idx, dist);
  EXPECT_EQ(idx, brute_knn(rows, q, 10, expect_dist));
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(dist[i], expect_dist[i], 1e-12);
}

TEST(KDTree, KnownAnswerAndTiesByIndex) {
  // Points on a line; the query at 2 is equally far from 1 and 3, and from 0 and 4.
  std::vector<std::vector<float>> const rows{{4}, {3}, {2.5f}, {1}, {0}};
  KDTree<std::vector<std::vector<float>>> const tree(1, rows, 1);
  std::vector<std::size_t> idx;
  std::vector<float> dist;
  ASSERT_EQ(tree.knn_search(std::vector<float>{2}, 5, idx, dist), 5u);
  EXPECT_EQ(idx, (std::vector<std::size_t>{2, 1, 3, 0, 4}));
  EXPECT_EQ(dist, (std::vector<float>{0.5f, 1, 1, 2, 2}));  // distances, not their squares
  // A tie at the k-th place goes to the lower index, whichever the tree meets first.
  for (std::size_t k = 1; k <= 5; ++k) {
    tree.knn_search(std::vector<float>{2}, k, idx, dist);
    std::vector<std::size_t> const order{2, 1, 3, 0, 4};
    EXPECT_EQ(idx, std::vector<std::size_t>(order.begin(), order.begin() + std::ptrdiff_t(k)));
  }
  // Many equal points: the lowest indices, in order.
  std::vector<std::vector<float>> const same(40, std::vector<float>{1, 1});
  KDTree<std::vector<std::vector<float>>> const flat(2, same, 3);
  flat.knn_search(std::vector<float>{0, 0}, 3, idx, dist);
  EXPECT_EQ(idx, (std::vector<std::size_t>{0, 1, 2}));
}

TEST(KDTree, AsksForMoreThanItHolds) {
  std::vector<std::vector<float>> const rows{{0, 0}, {3, 4}};
  KDTree<std::vector<std::vector<float>>> const tree(2, rows);
  std::vector<std::size_t> idx;
  std::vector<float> dist;
  EXPECT_EQ(tree.knn_search(std::vector<float>{0, 0}, 5, idx, dist), 2u);
  EXPECT_EQ(idx, (std::vector<std::size_t>{0, 1}));
  EXPECT_FLOAT_EQ(dist[1], 5.0f);

  KDTree<std::vector<std::vector<float>>> const empty(2, {});
  EXPECT_EQ(empty.knn_search(std::vector<float>{0, 0}, 2, idx, dist), 0u);
  EXPECT_TRUE(idx.empty());
}

TEST(KDTree, RefusesRowsOfTheWrongLength) {
  std::vector<std::vector<float>> const rows{{0, 0}, {1}};
  EXPECT_THROW((KDTree<std::vector<std::vector<float>>>(2, rows)), ArgumentErr);
  std::vector<std::vector<float>> const good{{0, 0}};
  KDTree<std::vector<std::vector<float>>> const tree(2, good);
  std::vector<std::size_t> idx;
  std::vector<float> dist;
  EXPECT_THROW(tree.knn_search(std::vector<float>{1, 2, 3}, 1, idx, dist), ArgumentErr);
  EXPECT_THROW(KDTreeIndex<float>(0, {}), ArgumentErr);
  EXPECT_THROW(KDTreeIndex<float>(3, std::vector<float>(4)), ArgumentErr);
}
