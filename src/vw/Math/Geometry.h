// Fitting functors (Table 11.1 of the guide) and the error metrics RANSAC scores them with.
//
// Each functor fits a 3x3 Matrix<double> H mapping the points of p1 onto those of p2
// (p2 ~ H p1 in homogeneous coordinates), least squares when given more than the minimum:
//
//   functor                              DOF  min  method
//   HomographyFittingFunctor             8    4    normalized DLT (Hartley), then for more
//                                                  than 4 points Levenberg-Marquardt on the
//                                                  transfer error
//   AffineFittingFunctor                 6    3    linear least squares
//   SimilarityFittingFunctor             4    3    closed form (rotation, scale, translation)
//   TranslationRotationFittingFunctor    3    2    closed form (rigid, Kabsch)
//   TranslationFittingFunctor            2    1    mean offset
//
//   std::vector<Vector3> p1 = ..., p2 = ...;          // (x, y, 1), or any w != 0
//   Matrix<double> H = HomographyFittingFunctor()(p1, p2);
//
// The containers are ranges (std::vector, ...) of Vector3 (homogeneous, divided by w) or
// Vector2 points, both of the same length. operator()(p1, p2, seed) also takes a starting
// guess: the homography starts its refinement from the better of the seed and the DLT (four
// pairs determine it exactly: no refinement, the seed is not used); the other functors have
// closed forms and ignore it. min_elements_needed_for_fit(sample)
// gives the minimum number of pairs (the argument, any point, is not used).
//
// Errors: ArgumentErr for containers of different lengths, fewer pairs than the minimum, a
// point at infinity (w = 0) or of a size other than 2 or 3; MathErr for a configuration
// that does not determine the transform: all points of p1 equal, or for the homography
// three of four points on a line (in either set) or, with more points, all on a line;
// for the affine fit all of p1 on a line. RANSAC skips samples whose fit throws MathErr.
#ifndef VW_MATH_GEOMETRY_H
#define VW_MATH_GEOMETRY_H

#include <vw/Core/Exception.h>
#include <vw/Math/Matrix.h>
#include <vw/Math/Vector.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <ranges>
#include <vector>

namespace vw::math {
namespace detail {

// The non-template fits (Geometry.cc), on n >= minimum Euclidean pairs; seed may be null.
Matrix3x3 fit_homography(Vector2 const* p1, Vector2 const* p2, std::size_t n,
                         Matrix3x3 const* seed, bool symmetric_error);
Matrix3x3 fit_affine(Vector2 const* p1, Vector2 const* p2, std::size_t n);
Matrix3x3 fit_similarity(Vector2 const* p1, Vector2 const* p2, std::size_t n);
Matrix3x3 fit_translation_rotation(Vector2 const* p1, Vector2 const* p2, std::size_t n);
Matrix3x3 fit_translation(Vector2 const* p1, Vector2 const* p2, std::size_t n);

/// A point of a fitting container as (x, y): Vector2 as is, Vector3 divided by w.
template <VectorLike V> Vector2 euclidean_point(V const& v, char const* who) {
  std::size_t const n = v.size();
  if (n == 2) return Vector2(double(v(0)), double(v(1)));
  if (n != 3) [[unlikely]]
    vw_throw(ArgumentErr() << who << ": points must be Vector2 or homogeneous Vector3, got a"
                           << " vector of size " << n);
  double const w = double(v(2));
  if (w == 0) vw_throw(ArgumentErr() << who << ": a point is at infinity (w = 0)");
  return Vector2(double(v(0)) / w, double(v(1)) / w);
}
/// euclidean_point, ArgumentErr unless both coordinates are finite.
template <VectorLike V> Vector2 finite_point(V const& v, char const* who) {
  Vector2 const p = euclidean_point(v, who);
  if (!std::isfinite(p(0)) || !std::isfinite(p(1)))
    vw_throw(ArgumentErr() << who << ": a point has a non-finite coordinate");
  return p;
}

/// The pairs of two fitting containers as Euclidean points, in place for small samples
/// (the minimal fits RANSAC makes) so that they do not allocate.
class PointPairs {
public:
  template <class C1, class C2>
  PointPairs(C1 const& p1, C2 const& p2, std::size_t minimum, char const* who) {
    std::size_t const n = std::ranges::size(p1);
    if (n != std::size_t(std::ranges::size(p2)))
      vw_throw(ArgumentErr() << who << ": " << n << " points in the first set and "
                             << std::ranges::size(p2) << " in the second");
    if (n < minimum)
      vw_throw(ArgumentErr() << who << ": " << n << " point pairs, at least " << minimum
                             << " are needed");
    if (n > kInPlace) {
      m_heap.resize(2 * n);
      m_p1 = m_heap.data();
    }
    m_size = n;
    std::size_t i = 0;
    for (auto const& p : p1) m_p1[i++] = finite_point(p, who);
    for (auto const& p : p2) m_p1[i++] = finite_point(p, who);
  }
  PointPairs(PointPairs const&) = delete;
  PointPairs& operator=(PointPairs const&) = delete;
  std::size_t size() const { return m_size; }
  Vector2 const* p1() const { return m_p1; }
  Vector2 const* p2() const { return m_p1 + m_size; }

private:
  static constexpr std::size_t kInPlace = 8;
  std::array<Vector2, 2 * kInPlace> m_local;
  std::vector<Vector2> m_heap;
  Vector2* m_p1 = m_local.data();
  std::size_t m_size = 0;
};

/// A seed argument as a Matrix3x3 (ArgumentErr unless it is 3x3).
template <MatrixLike M> Matrix3x3 seed_matrix(M const& seed, char const* who) {
  if (seed.rows() != 3 || seed.cols() != 3)
    vw_throw(ArgumentErr() << who << ": the seed must be 3x3, got " << seed.rows() << "x"
                           << seed.cols());
  return Matrix3x3(seed);
}

/// The shared shape of the functors: Derived::kMinimum, kName and fit(PointPairs, seed*).
template <class Derived> struct FittingFunctorBase {
  template <class ContainerT>
  Matrix<double> operator()(ContainerT const& p1, ContainerT const& p2) const {
    PointPairs pairs(p1, p2, Derived::kMinimum, Derived::kName);
    return Matrix<double>(static_cast<Derived const&>(*this).fit(pairs, nullptr));
  }
  template <class ContainerT, MatrixLike M>
  Matrix<double> operator()(ContainerT const& p1, ContainerT const& p2, M const& seed) const {
    PointPairs pairs(p1, p2, Derived::kMinimum, Derived::kName);
    Matrix3x3 const s = seed_matrix(seed, Derived::kName);
    return Matrix<double>(static_cast<Derived const&>(*this).fit(pairs, &s));
  }
  template <class C> std::size_t min_elements_needed_for_fit(C const& /*sample*/) const {
    return Derived::kMinimum;
  }
};

} // namespace detail

/// 8 DOF (projective). Normalized DLT; with more than 4 points refined by Levenberg-Marquardt
/// on the forward transfer error sum |p2 - H p1|^2 (the default, what
/// InterestPointErrorMetric measures) or the symmetric one, + |p1 - H^-1 p2|^2. The result
/// is scaled so that H(2,2) = 1 (unless that entry is 0).
struct HomographyFittingFunctor : detail::FittingFunctorBase<HomographyFittingFunctor> {
  static constexpr std::size_t kMinimum = 4;
  static constexpr char const* kName = "HomographyFittingFunctor";
  HomographyFittingFunctor() = default;
  explicit HomographyFittingFunctor(bool symmetric_error) : symmetric(symmetric_error) {}
  bool symmetric = false;
  Matrix3x3 fit(detail::PointPairs const& p, Matrix3x3 const* seed) const {
    return detail::fit_homography(p.p1(), p.p2(), p.size(), seed, symmetric);
  }
};

/// 6 DOF: rotation, translation, scaling and skew; linear least squares.
struct AffineFittingFunctor : detail::FittingFunctorBase<AffineFittingFunctor> {
  static constexpr std::size_t kMinimum = 3;
  static constexpr char const* kName = "AffineFittingFunctor";
  Matrix3x3 fit(detail::PointPairs const& p, Matrix3x3 const*) const {
    return detail::fit_affine(p.p1(), p.p2(), p.size());
  }
};

/// 4 DOF: rotation, uniform scale and translation; least squares in closed form.
struct SimilarityFittingFunctor : detail::FittingFunctorBase<SimilarityFittingFunctor> {
  static constexpr std::size_t kMinimum = 3;
  static constexpr char const* kName = "SimilarityFittingFunctor";
  Matrix3x3 fit(detail::PointPairs const& p, Matrix3x3 const*) const {
    return detail::fit_similarity(p.p1(), p.p2(), p.size());
  }
};

/// 3 DOF (Euclidean): rotation and translation; least squares in closed form.
struct TranslationRotationFittingFunctor
    : detail::FittingFunctorBase<TranslationRotationFittingFunctor> {
  static constexpr std::size_t kMinimum = 2;
  static constexpr char const* kName = "TranslationRotationFittingFunctor";
  Matrix3x3 fit(detail::PointPairs const& p, Matrix3x3 const*) const {
    return detail::fit_translation_rotation(p.p1(), p.p2(), p.size());
  }
};

/// 2 DOF: the mean offset p2 - p1.
struct TranslationFittingFunctor : detail::FittingFunctorBase<TranslationFittingFunctor> {
  static constexpr std::size_t kMinimum = 1;
  static constexpr char const* kName = "TranslationFittingFunctor";
  Matrix3x3 fit(detail::PointPairs const& p, Matrix3x3 const*) const {
    return detail::fit_translation(p.p1(), p.p2(), p.size());
  }
};

// ---- Error metrics: the distance of a pair under H -------------------------------------

/// |p2 - H p1|, the plain Euclidean distance (no division by w). H is rows x cols with
/// p1.size() == cols and p2.size() == rows (ArgumentErr otherwise).
struct L2NormErrorMetric {
  template <MatrixLike M, VectorLike V1, VectorLike V2>
  double operator()(M const& H, V1 const& p1, V2 const& p2) const {
    if (H.cols() != p1.size() || H.rows() != p2.size())
      vw_throw(ArgumentErr() << "L2NormErrorMetric: a " << H.rows() << "x" << H.cols()
                             << " matrix with points of sizes " << p1.size() << " and "
                             << p2.size());
    double s = 0;
    for (std::size_t i = 0; i < H.rows(); ++i) {
      double q = 0;
      for (std::size_t j = 0; j < H.cols(); ++j) q += double(H(i, j)) * double(p1(j));
      double const d = double(p2(i)) - q;
      s += d * d;
    }
    return std::sqrt(s);
  }
};

/// The Euclidean distance in dim dimensions after dividing by the last coordinate:
/// |dehom(H p1) - dehom(p2)|, with H of size dim+1 and points of size dim+1 (homogeneous)
/// or dim (w = 1). Infinite when H p1 is at infinity.
template <std::size_t dim> struct HomogeneousL2NormErrorMetric {
  template <MatrixLike M, VectorLike V1, VectorLike V2>
  double operator()(M const& H, V1 const& p1, V2 const& p2) const {
    constexpr std::size_t D = dim + 1;
    if (H.rows() != D || H.cols() != D || (p1.size() != D && p1.size() != dim) ||
        (p2.size() != D && p2.size() != dim))
      vw_throw(ArgumentErr() << "HomogeneousL2NormErrorMetric<" << dim << ">: a " << H.rows()
                             << "x" << H.cols() << " matrix with points of sizes " << p1.size()
                             << " and " << p2.size());
    auto const x1 = [&](std::size_t j) { return j < p1.size() ? double(p1(j)) : 1.0; };
    double const w2 = p2.size() == D ? double(p2(dim)) : 1.0;
    double q[D];
    for (std::size_t i = 0; i < D; ++i) {
      double acc = double(H(i, 0)) * x1(0);
      for (std::size_t j = 1; j < D; ++j) acc += double(H(i, j)) * x1(j);
      q[i] = acc;
    }
    if (q[dim] == 0) return std::numeric_limits<double>::infinity();
    double s = 0;
    for (std::size_t i = 0; i < dim; ++i) {
      double const d = q[i] / q[dim] - double(p2(i)) / w2;
      s += d * d;
    }
    return std::sqrt(s);
  }
};

/// The image-plane distance of a match, in pixels.
using InterestPointErrorMetric = HomogeneousL2NormErrorMetric<2>;

} // namespace vw::math

#endif // VW_MATH_GEOMETRY_H
