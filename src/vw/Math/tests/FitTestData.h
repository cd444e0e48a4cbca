// Point sets with known transforms, shared by the Geometry and RANSAC tests.
#ifndef VW_MATH_TESTS_FIT_TEST_DATA_H
#define VW_MATH_TESTS_FIT_TEST_DATA_H

#include <vw/Math/Matrix.h>
#include <vw/Math/Vector.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace vw::test {

/// A perspective map of a 640 x 480 image: rotation, scale, shear, translation, tilt.
inline Matrix3x3 known_homography() {
  return Matrix3x3(0.95, -0.22, 48.0, 0.18, 1.05, -31.0, 2.1e-4, -1.3e-4, 1.0);
}

/// H p, dehomogenized, as (x, y, 1).
inline Vector3 map_point(Matrix3x3 const& H, Vector3 const& p) {
  Vector3 const q = H * p;
  return Vector3(q(0) / q(2), q(1) / q(2), 1.0);
}

/// n points spread uniformly over [0, 640) x [0, 480), as (x, y, 1).
inline std::vector<Vector3> image_points(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0, 640), uy(0, 480);
  std::vector<Vector3> p(n);
  for (auto& v : p) v = Vector3(ux(rng), uy(rng), 1.0);
  return p;
}

inline std::vector<Vector3> mapped(Matrix3x3 const& H, std::vector<Vector3> const& p) {
  std::vector<Vector3> q;
  for (auto const& v : p) q.push_back(map_point(H, v));
  return q;
}

/// p with Gaussian noise of standard deviation sigma added to x and y.
inline std::vector<Vector3> noisy(std::vector<Vector3> p, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, sigma);
  for (auto& v : p) v(0) += g(rng), v(1) += g(rng);
  return p;
}

/// Matches for RANSAC: n pairs, the first (1 - outlier_share) n of them (x, H x) with
/// noise sigma in the second image, the rest moved to a random point at least 30 pixels
/// away from H x; then shuffled. `truth` gets the indices of the inliers, ascending.
struct Matches {
  std::vector<Vector3> p1, p2;
  std::vector<int> truth;
};
inline Matches matches(Matrix3x3 const& H, std::size_t n, double outlier_share, double sigma,
                       unsigned seed) {
  std::vector<Vector3> const a = image_points(n, seed);
  std::vector<Vector3> b = noisy(mapped(H, a), sigma, seed + 1);
  std::size_t const inliers = n - std::size_t(std::lround(outlier_share * double(n)));
  std::mt19937 rng(seed + 2);
  std::uniform_real_distribution<double> ux(-20, 660), uy(-20, 500);
  for (std::size_t i = inliers; i < n; ++i) {
    Vector3 const t = map_point(H, a[i]);
    do b[i] = Vector3(ux(rng), uy(rng), 1.0);
    while (std::hypot(b[i](0) - t(0), b[i](1) - t(1)) < 30);
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  Matches m;
  for (std::size_t k = 0; k < n; ++k) {
    m.p1.push_back(a[order[k]]);
    m.p2.push_back(b[order[k]]);
    if (order[k] < inliers) m.truth.push_back(int(k));
  }
  return m;
}

/// The largest distance between H x and G x over a grid of the 640 x 480 image.
inline double max_map_difference(Matrix3x3 const& H, Matrix3x3 const& G) {
  double worst = 0;
  for (double y = 0; y <= 480; y += 40)
    for (double x = 0; x <= 640; x += 40) {
      Vector3 const a = map_point(H, Vector3(x, y, 1)), b = map_point(G, Vector3(x, y, 1));
      worst = std::max(worst, std::hypot(a(0) - b(0), a(1) - b(1)));
    }
  return worst;
}

} // namespace vw::test

#endif // VW_MATH_TESTS_FIT_TEST_DATA_H
