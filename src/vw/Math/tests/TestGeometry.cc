// Tests of vw/Math/Geometry.h: every fitting functor recovers a known transform from exact
// data (to 1e-9) and gives the least-squares answer on noisy data (against an independent
// solution, or by optimality); degenerate input throws; the error metrics' values.
#include <vw/Math/Geometry.h>
#include <vw/Math/LinearAlgebra.h>

#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "FitTestData.h"
#include "MatrixExpect.h"

using namespace vw;
using namespace vw::math;
using vw::test::image_points;
using vw::test::known_homography;
using vw::test::mapped;
using vw::test::noisy;

namespace {

using vw::test::expect_near;

Matrix3x3 similarity(double scale, double theta, double tx, double ty) {
  double const c = scale * std::cos(theta), s = scale * std::sin(theta);
  return Matrix3x3(c, -s, tx, s, c, ty, 0, 0, 1);
}

// Sum of squared forward transfer errors |p2 - H p1|^2 (dehomogenized).
double forward_cost(Matrix<double> const& H, std::vector<Vector3> const& p1,
                    std::vector<Vector3> const& p2) {
  double c = 0;
  for (std::size_t i = 0; i < p1.size(); ++i) {
    double const e = InterestPointErrorMetric()(H, p1[i], p2[i]);
    c += e * e;
  }
  return c;
}
double symmetric_cost(Matrix<double> const& H, std::vector<Vector3> const& p1,
                      std::vector<Vector3> const& p2) {
  return forward_cost(H, p1, p2) + forward_cost(Matrix<double>(inverse(Matrix3x3(H))), p2, p1);
}

template <class Fit> std::string message_of(Fit const& fit, std::vector<Vector3> const& p1,
                                            std::vector<Vector3> const& p2) {
  try {
    fit(p1, p2);
  } catch (MathErr const& e) {
    return e.message();
  }
  return "no MathErr";
}

} // namespace

TEST(Geometry, MinimumElements) {
  Vector3 const any;
  EXPECT_EQ(HomographyFittingFunctor().min_elements_needed_for_fit(any), 4u);
  EXPECT_EQ(AffineFittingFunctor().min_elements_needed_for_fit(any), 3u);
  EXPECT_EQ(SimilarityFittingFunctor().min_elements_needed_for_fit(any), 3u);
  EXPECT_EQ(TranslationRotationFittingFunctor().min_elements_needed_for_fit(any), 2u);
  EXPECT_EQ(TranslationFittingFunctor().min_elements_needed_for_fit(any), 1u);
}

TEST(Geometry, HomographyFromFourExactPoints) {
  Matrix3x3 const H = known_homography();
  std::vector<Vector3> const p1 = {{10, 20, 1}, {600, 35, 1}, {580, 450, 1}, {40, 470, 1}};
  Matrix<double> const fit = HomographyFittingFunctor()(p1, mapped(H, p1));
  ASSERT_EQ(fit.rows(), 3u);
  ASSERT_EQ(fit.cols(), 3u);
  EXPECT_EQ(fit(2, 2), 1.0);
  // Relative to each entry's magnitude: the perspective terms are of order 1e-4.
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      EXPECT_NEAR(fit(i, j), H(i, j), 1e-9 * std::max(1.0, std::abs(H(i, j))) + 1e-13);
  EXPECT_LT(vw::test::max_map_difference(Matrix3x3(fit), H), 1e-9);
}

TEST(Geometry, HomographyFromManyExactPoints) {
  Matrix3x3 const H = known_homography();
  auto const p1 = image_points(60, 1);
  for (bool symmetric : {false, true}) {
    Matrix<double> const fit = HomographyFittingFunctor(symmetric)(p1, mapped(H, p1));
    EXPECT_LT(vw::test::max_map_difference(Matrix3x3(fit), H), 1e-9) << symmetric;
  }
}

TEST(Geometry, HomographyNoisyIsTheLeastSquaresFit) {
  Matrix3x3 const H = known_homography();
  auto const p1 = image_points(200, 2);
  auto const p2 = noisy(mapped(H, p1), 0.5, 3);
  Matrix<double> const fit = HomographyFittingFunctor()(p1, p2);
  // Close to the truth, and at least as good a fit to the data as the truth itself (the
  // least-squares optimum of the forward error; the DLT alone is not).
  EXPECT_LT(vw::test::max_map_difference(Matrix3x3(fit), H), 0.5);
  EXPECT_LT(forward_cost(fit, p1, p2), forward_cost(Matrix<double>(H), p1, p2));
  // Small moves of any entry do not lower the cost: a local minimum.
  double const c0 = forward_cost(fit, p1, p2);
  for (std::size_t k = 0; k < 8; ++k)
    for (double sign : {-1.0, 1.0}) {
      Matrix<double> moved = fit;
      moved(k / 3, k % 3) += sign * 1e-6 * std::max(1e-2, std::abs(fit(k / 3, k % 3)));
      EXPECT_GE(forward_cost(moved, p1, p2), c0 * (1 - 1e-12)) << k;
    }
  // The symmetric variant minimizes the symmetric error instead.
  Matrix<double> const sym = HomographyFittingFunctor(true)(p1, p2);
  EXPECT_LT(vw::test::max_map_difference(Matrix3x3(sym), H), 0.5);
  EXPECT_LT(symmetric_cost(sym, p1, p2), symmetric_cost(fit, p1, p2));
  EXPECT_LT(forward_cost(fit, p1, p2), forward_cost(sym, p1, p2));
}

TEST(Geometry, HomographySeedReachesTheSameOptimum) {
  Matrix3x3 const H = known_homography();
  auto const p1 = image_points(100, 4);
  auto const p2 = noisy(mapped(H, p1), 1.0, 5);
  Matrix<double> const plain = HomographyFittingFunctor()(p1, p2);
  Matrix3x3 seed = H;
  seed(0, 2) += 3;
  seed(2, 0) += 2e-5;
  Matrix<double> const seeded = HomographyFittingFunctor()(p1, p2, seed);
  EXPECT_LT(vw::test::max_map_difference(Matrix3x3(plain), Matrix3x3(seeded)), 1e-6);
  EXPECT_THROW(HomographyFittingFunctor()(p1, p2, Matrix<double>(2, 2)), ArgumentErr);
}

TEST(Geometry, PointForms) {
  // Vector2, and Vector3 with any w != 0, give the same fit as (x, y, 1).
  Matrix3x3 const H = known_homography();
  auto const p1 = image_points(12, 6);
  auto const p2 = mapped(H, p1);
  std::vector<Vector2> a, b;
  std::vector<Vector3> a3, b3;
  for (std::size_t i = 0; i < p1.size(); ++i) {
    a.emplace_back(p1[i](0), p1[i](1));
    b.emplace_back(p2[i](0), p2[i](1));
    a3.push_back(p1[i] * 2.0);
    b3.push_back(p2[i] * -0.5);
  }
  Matrix<double> const ref = HomographyFittingFunctor()(p1, p2);
  expect_near(HomographyFittingFunctor()(a, b), ref, 1e-12);
  EXPECT_LT(vw::test::max_map_difference(Matrix3x3(HomographyFittingFunctor()(a3, b3)), H), 1e-9);
  expect_near(AffineFittingFunctor()(a, b), AffineFittingFunctor()(p1, p2), 1e-12);
}

TEST(Geometry, HomographyDegenerate) {
  HomographyFittingFunctor const fit;
  Matrix3x3 const H = known_homography();
  // Three of four on a line (x = y), in the first set and then in the second.
  std::vector<Vector3> const line3 = {{10, 10, 1}, {200, 200, 1}, {400, 400, 1}, {50, 300, 1}};
  EXPECT_THAT(message_of(fit, line3, mapped(H, line3)), testing::HasSubstr("on one line"));
  // (A homography maps lines to lines: only an outlier sample is collinear on one side.)
  EXPECT_THAT(message_of(fit, image_points(4, 5), line3), testing::HasSubstr("second set"));
  // All of many points on a line.
  std::vector<Vector3> line;
  for (int i = 0; i < 10; ++i) line.emplace_back(10.0 * i, 5.0 + 3.0 * i, 1);
  EXPECT_THAT(message_of(fit, line, mapped(H, line)), testing::HasSubstr("on one line"));
  // All points equal.
  std::vector<Vector3> const same(6, Vector3(3, 4, 1));
  EXPECT_THAT(message_of(fit, same, image_points(6, 7)), testing::HasSubstr("coincide"));
  // Sizes, counts and malformed points.
  auto const p = image_points(5, 8);
  EXPECT_THROW(fit(p, image_points(6, 9)), ArgumentErr);
  EXPECT_THROW(fit(image_points(3, 9), image_points(3, 10)), ArgumentErr);
  std::vector<Vector3> bad = p;
  bad[2](2) = 0;
  EXPECT_THROW(fit(bad, p), ArgumentErr);
  bad[2] = Vector3(std::numeric_limits<double>::quiet_NaN(), 1, 1);
  EXPECT_THROW(fit(p, bad), ArgumentErr);
  std::vector<Vector<double>> wrong_size(5, Vector<double>(4));
  EXPECT_THROW(fit(wrong_size, wrong_size), ArgumentErr);
}

TEST(Geometry, AffineExactAndLeastSquares) {
  Matrix3x3 const A(1.1, 0.3, -12, -0.2, 0.8, 40, 0, 0, 1);
  auto const p1 = image_points(3, 11);
  expect_near(AffineFittingFunctor()(p1, mapped(A, p1)), A, 1e-9);
  auto const q1 = image_points(50, 12);
  expect_near(AffineFittingFunctor()(q1, mapped(A, q1)), A, 1e-9);
  // Noisy: the answer of an independent linear least squares, [x y 1] [a b t] = x'.
  auto const q2 = noisy(mapped(A, q1), 2.0, 13);
  Matrix<double> m(q1.size(), 3);
  Matrix<double> rhs(q1.size(), 2);
  for (std::size_t i = 0; i < q1.size(); ++i) {
    m(i, 0) = q1[i](0), m(i, 1) = q1[i](1), m(i, 2) = 1;
    rhs(i, 0) = q2[i](0), rhs(i, 1) = q2[i](1);
  }
  Matrix<double> const x = least_squares(m, rhs);
  Matrix3x3 const want(x(0, 0), x(1, 0), x(2, 0), x(0, 1), x(1, 1), x(2, 1), 0, 0, 1);
  expect_near(AffineFittingFunctor()(q1, q2), want, 1e-9);
  // Collinear or coincident first set.
  std::vector<Vector3> line = {{0, 0, 1}, {1, 2, 1}, {2, 4, 1}, {5, 10, 1}};
  EXPECT_THAT(message_of(AffineFittingFunctor(), line, image_points(4, 1)), testing::HasSubstr("on one line"));
  EXPECT_THROW(AffineFittingFunctor()(image_points(2, 1), image_points(2, 2)), ArgumentErr);
}

TEST(Geometry, SimilarityExactAndLeastSquares) {
  Matrix3x3 const S = similarity(1.3, 0.4, 25, -17);
  auto const p1 = image_points(3, 21);
  expect_near(SimilarityFittingFunctor()(p1, mapped(S, p1)), S, 1e-9);
  // Noisy: the linear least squares in (a, b, tx, ty) of x' = a x - b y + tx, y' = b x + a y + ty.
  auto const q1 = image_points(80, 22);
  auto const q2 = noisy(mapped(S, q1), 1.5, 23);
  Matrix<double> m(2 * q1.size(), 4);
  Vector<double> rhs(2 * q1.size());
  for (std::size_t i = 0; i < q1.size(); ++i) {
    double const x = q1[i](0), y = q1[i](1);
    m(2 * i, 0) = x, m(2 * i, 1) = -y, m(2 * i, 2) = 1;
    m(2 * i + 1, 0) = y, m(2 * i + 1, 1) = x, m(2 * i + 1, 3) = 1;
    rhs(2 * i) = q2[i](0), rhs(2 * i + 1) = q2[i](1);
  }
  Vector<double> const v = least_squares(m, rhs);
  expect_near(SimilarityFittingFunctor()(q1, q2), Matrix3x3(v(0), -v(1), v(2), v(1), v(0), v(3), 0, 0, 1), 1e-9);
  std::vector<Vector3> const same(4, Vector3(7, 7, 1));
  EXPECT_THAT(message_of(SimilarityFittingFunctor(), same, image_points(4, 1)), testing::HasSubstr("coincide"));
  EXPECT_THAT(message_of(TranslationRotationFittingFunctor(), same, image_points(4, 1)),
              testing::HasSubstr("coincide"));
}

TEST(Geometry, TranslationRotationExactAndOptimal) {
  Matrix3x3 const R = similarity(1.0, -0.7, -60, 33);
  auto const p1 = image_points(2, 31);
  expect_near(TranslationRotationFittingFunctor()(p1, mapped(R, p1)), R, 1e-9);
  auto const q1 = image_points(60, 32);
  auto const q2 = noisy(mapped(R, q1), 1.0, 33);
  Matrix<double> const fit = TranslationRotationFittingFunctor()(q1, q2);
  // A rigid map (orthonormal rotation part), close to the truth, and a minimum of the cost
  // over the angle and the translation.
  EXPECT_NEAR(fit(0, 0) * fit(0, 0) + fit(1, 0) * fit(1, 0), 1, 1e-12);
  EXPECT_NEAR(fit(0, 0), fit(1, 1), 1e-12);
  EXPECT_NEAR(fit(0, 1), -fit(1, 0), 1e-12);
  EXPECT_LT(vw::test::max_map_difference(Matrix3x3(fit), R), 1.0);
  double const theta = std::atan2(fit(1, 0), fit(0, 0));
  double const c0 = forward_cost(fit, q1, q2);
  for (int k = 0; k < 3; ++k)
    for (double d : {-1e-4, 1e-4}) {
      double th = theta, tx = fit(0, 2), ty = fit(1, 2);
      (k == 0 ? th : k == 1 ? tx : ty) += d;
      // Keep the rotation about the first set's centroid fixed when the angle moves.
      Matrix3x3 moved = similarity(1, th, tx, ty);
      if (k == 0) {
        Vector3 c;
        for (auto const& p : q1) c += p / double(q1.size());
        Vector3 const shift = fit * c - moved * c;
        moved(0, 2) += shift(0), moved(1, 2) += shift(1);
      }
      EXPECT_GT(forward_cost(Matrix<double>(moved), q1, q2), c0) << k << " " << d;
    }
}

TEST(Geometry, TranslationIsTheMeanOffset) {
  auto const p1 = image_points(1, 41);
  Matrix3x3 const T(1, 0, 12.5, 0, 1, -3.25, 0, 0, 1);
  expect_near(TranslationFittingFunctor()(p1, mapped(T, p1)), T, 1e-9);
  std::vector<Vector3> const a = {{0, 0, 1}, {10, 0, 1}, {0, 10, 1}};
  std::vector<Vector3> const b = {{1, 2, 1}, {12, 2, 1}, {0, 14, 1}};  // offsets (1,2) (2,2) (0,4)
  expect_near(TranslationFittingFunctor()(a, b), Matrix3x3(1, 0, 1, 0, 1, 8.0 / 3, 0, 0, 1), 1e-12);
  EXPECT_THROW(TranslationFittingFunctor()(std::vector<Vector3>(), std::vector<Vector3>()), ArgumentErr);
}

TEST(Geometry, ErrorMetrics) {
  Matrix<double> const H(Matrix3x3(2, 0, 1, 0, 2, -1, 0, 0, 1));
  // L2: no dehomogenization; (2*1+1, 2*2-1, 1) - (0, 0, 1) = (3, 3, 0).
  EXPECT_DOUBLE_EQ(L2NormErrorMetric()(H, Vector3(1, 2, 1), Vector3(0, 0, 1)), std::sqrt(18.0));
  EXPECT_THROW(L2NormErrorMetric()(H, Vector2(1, 2), Vector3(0, 0, 1)), ArgumentErr);
  // Homogeneous: H (2, 4, 2) = (6, 6, 2) -> (3, 3); p2 (8, 14, 2) -> (4, 7): distance sqrt(17).
  HomogeneousL2NormErrorMetric<2> const hom;
  EXPECT_DOUBLE_EQ(hom(H, Vector3(2, 4, 2), Vector3(8, 14, 2)), std::sqrt(17.0));
  EXPECT_DOUBLE_EQ(hom(H, Vector2(1, 2), Vector2(4, 7)), std::sqrt(17.0));
  EXPECT_TRUE((std::is_same_v<InterestPointErrorMetric, HomogeneousL2NormErrorMetric<2>>));
  Matrix<double> const to_infinity(Matrix3x3(1, 0, 0, 0, 1, 0, 1, 0, 0));  // w = x
  EXPECT_EQ(hom(to_infinity, Vector3(0, 5, 1), Vector3(0, 0, 1)), std::numeric_limits<double>::infinity());
  EXPECT_THROW(hom(Matrix<double>(2, 2), Vector3(0, 5, 1), Vector3(0, 0, 1)), ArgumentErr);
  // In three dimensions.
  Matrix<double> id(4, 4);
  id.set_identity();
  EXPECT_DOUBLE_EQ(HomogeneousL2NormErrorMetric<3>()(id, Vector4(2, 4, 6, 2), Vector3(1, 2, 7)), 4.0);
}
