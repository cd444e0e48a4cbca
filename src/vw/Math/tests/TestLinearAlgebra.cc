// Tests of vw/Math/LinearAlgebra.h: SVD, eigen decompositions, solves, least squares,
// pseudoinverse and null space, against known results and reconstructions.
#include <vw/Math/LinearAlgebra.h>

#include <gtest/gtest.h>

#include "MatrixExpect.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <vector>

using namespace vw;

namespace {
using vw::test::expect_near;
template <class S> Matrix<double> diag(S const& s, std::size_t rows, std::size_t cols) {
  Matrix<double> d(rows, cols);
  for (std::size_t i = 0; i < s.size(); ++i) d(i, i) = s(i);
  return d;
}
Matrix<double> identity(std::size_t n) {
  Matrix<double> id(n, n);
  id.set_identity();
  return id;
}
// Full rank: its leading square block is diagonally dominant.
Matrix<double> sample(std::size_t rows, std::size_t cols) {
  Matrix<double> a(rows, cols);
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j)
      a(i, j) = 1.0 / double(i + j + 1) + (i == j ? 2.0 : 0.0) - 0.3 * double(i);
  return a;
}
} // namespace

TEST(LinearAlgebra, SingularValues) {
  Vector<double> s;
  svd(Matrix2x2(3, 0, 0, -5), s);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s(0), 5, 1e-12);
  EXPECT_NEAR(s(1), 3, 1e-12);
  // ((1,2)(3,4)): sigma^2 = 15 +- sqrt(221).
  Vector2 s2;
  svd(Matrix2x2(1, 2, 3, 4), s2);
  EXPECT_NEAR(s2(0), std::sqrt(15 + std::sqrt(221.0)), 1e-12);
  EXPECT_NEAR(s2(1), std::sqrt(15 - std::sqrt(221.0)), 1e-12);
  Vector3 wrong;
  EXPECT_THROW(svd(Matrix2x2(1, 2, 3, 4), wrong), ArgumentErr);
  Vector<float> sf;
  svd(Matrix2x2f(3, 0, 0, -5), sf);
  EXPECT_NEAR(sf(0), 5.f, 1e-5f);
}

TEST(LinearAlgebra, ThinSVDReconstructs) {
  for (auto [m, n] : {std::pair{4, 3}, std::pair{3, 5}, std::pair{3, 3}}) {
    Matrix<double> a = sample(m, n), u, vt;
    Vector<double> s;
    svd(a, u, s, vt);
    const std::size_t k = std::min(m, n);
    ASSERT_EQ(u.rows(), std::size_t(m));
    ASSERT_EQ(u.cols(), k);
    ASSERT_EQ(vt.rows(), k);
    ASSERT_EQ(vt.cols(), std::size_t(n));
    expect_near(u * diag(s, k, k) * vt, a, 1e-10);
    expect_near(transpose(u) * u, identity(k), 1e-10);
    for (std::size_t i = 1; i < k; ++i) EXPECT_GE(s(i - 1), s(i));
  }
}

TEST(LinearAlgebra, CompleteSVDReconstructs) {
  Matrix<double> a = sample(4, 2), u, vt;
  Vector<double> s;
  complete_svd(a, u, s, vt);
  ASSERT_EQ(u.rows(), 4u);
  ASSERT_EQ(u.cols(), 4u);
  ASSERT_EQ(vt.rows(), 2u);
  expect_near(u * diag(s, 4, 2) * vt, a, 1e-10);
  expect_near(transpose(u) * u, identity(4), 1e-10);
  expect_near(vt * transpose(vt), identity(2), 1e-10);
  // Fixed-size outputs work when they have the right size.
  Matrix3x3 a3(2, 0, 0, 0, 3, 0, 0, 0, 1), u3, vt3;
  Vector3 s3;
  complete_svd(a3, u3, s3, vt3);
  EXPECT_NEAR(s3(0), 3, 1e-12);
  expect_near(u3 * diag(s3, 3, 3) * vt3, a3, 1e-12);
}

TEST(LinearAlgebra, Eigen) {
  // Upper triangular: eigenvalues are the diagonal.
  Matrix3x3 a(2, 1, 0, 0, 3, 1, 0, 0, 5);
  Vector<std::complex<double>> e;
  eigen(a, e);
  ASSERT_EQ(e.size(), 3u);
  std::vector<double> re;
  for (auto z : e) {
    EXPECT_NEAR(z.imag(), 0, 1e-12);
    re.push_back(z.real());
  }
  std::sort(re.begin(), re.end());
  EXPECT_NEAR(re[0], 2, 1e-12);
  EXPECT_NEAR(re[1], 3, 1e-12);
  EXPECT_NEAR(re[2], 5, 1e-12);
  // A rotation by 90 degrees: eigenvalues +-i, and A v = e v for each eigenvector.
  Matrix2x2 r(0, -1, 1, 0);
  Matrix<std::complex<double>> v;
  eigen(r, e, v);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NEAR(std::abs(e(0).imag()), 1, 1e-12);
  EXPECT_NEAR(e(0).real(), 0, 1e-12);
  EXPECT_NEAR(std::abs(e(0) + e(1)), 0, 1e-12);
  for (std::size_t k = 0; k < 2; ++k) {
    Vector<std::complex<double>> vk = select_col(v, k);
    auto lhs = r * vk;
    auto rhs = vk * e(k);
    for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(std::abs(lhs(i) - rhs(i)), 0, 1e-12);
  }
  EXPECT_THROW(eigen(Matrix<double>(2, 3), e), ArgumentErr);
}

TEST(LinearAlgebra, SymmetricEigen) {
  Matrix2x2 a(2, 1, 1, 2);
  Vector2 e;
  Matrix2x2 v;
  sym_eigen(a, e, v);
  EXPECT_NEAR(e(0), 1, 1e-12);  // ascending
  EXPECT_NEAR(e(1), 3, 1e-12);
  expect_near(v * diag(e, 2, 2) * transpose(v), a, 1e-12);
  expect_near(transpose(v) * v, Matrix2x2(1, 0, 0, 1), 1e-12);
  Vector<float> ef;
  sym_eigen(Matrix3x3f(4, 0, 0, 0, 1, 0, 0, 0, 2), ef);
  EXPECT_NEAR(ef(0), 1.f, 1e-6f);
  EXPECT_NEAR(ef(1), 2.f, 1e-6f);
  EXPECT_NEAR(ef(2), 4.f, 1e-6f);
}

TEST(LinearAlgebra, Solve) {
  Matrix3x3 a(2, 1, -1, -3, -1, 2, -2, 1, 2);
  auto x = solve(a, Vector3(8, -11, -3));
  ASSERT_EQ(x.size(), 3u);
  EXPECT_NEAR(x(0), 2, 1e-12);
  EXPECT_NEAR(x(1), 3, 1e-12);
  EXPECT_NEAR(x(2), -1, 1e-12);
  Matrix<double> b(3, 2);
  select_col(b, 0) = Vector3(8, -11, -3);
  select_col(b, 1) = a * Vector3(1, 1, 1);
  auto xs = solve(a, b);
  expect_near(xs, Matrix<double, 3, 2>(2, 1, 3, 1, -1, 1), 1e-12);
  EXPECT_THROW(solve(Matrix2x2(1, 2, 2, 4), Vector2(1, 1)), MathErr);
  EXPECT_THROW(solve(a, Vector2(1, 1)), ArgumentErr);
  EXPECT_THROW(solve(Matrix<double>(2, 3), Vector2(1, 1)), ArgumentErr);
  auto xf = solve(Matrix2x2f(2, 0, 0, 4), Vector2f(1, 1));
  static_assert(std::is_same_v<decltype(xf), Vector<float>>);
  EXPECT_NEAR(xf(1), 0.25f, 1e-7f);
}

TEST(LinearAlgebra, LeastSquares) {
  // Fit y = 1 + 2 t exactly through four points.
  Matrix<double> a(4, 2);
  Vector<double> y(4);
  for (int i = 0; i < 4; ++i) {
    a(i, 0) = 1;
    a(i, 1) = i;
    y(i) = 1 + 2 * i;
  }
  auto x = least_squares(a, y);
  ASSERT_EQ(x.size(), 2u);
  EXPECT_NEAR(x(0), 1, 1e-12);
  EXPECT_NEAR(x(1), 2, 1e-12);
  // Inconsistent: mean of (0, 2) is 1.
  auto m = least_squares(Matrix<double>(2, 1, std::vector<double>{1, 1}.data()), Vector2(0, 2));
  EXPECT_NEAR(m(0), 1, 1e-12);
  // Underdetermined: minimum-norm solution of x + y = 2 is (1, 1).
  auto u = least_squares(Matrix<double, 1, 2>(1, 1), Vector<double>(1, std::vector<double>{2}.data()));
  ASSERT_EQ(u.size(), 2u);
  EXPECT_NEAR(u(0), 1, 1e-12);
  EXPECT_NEAR(u(1), 1, 1e-12);
  EXPECT_THROW(least_squares(a, Vector3()), ArgumentErr);
}

TEST(LinearAlgebra, Pseudoinverse) {
  Matrix<double> a = sample(4, 3);
  auto p = pseudoinverse(a);
  ASSERT_EQ(p.rows(), 3u);
  ASSERT_EQ(p.cols(), 4u);
  expect_near(p * a, identity(3), 1e-10);
  expect_near(a * p * a, a, 1e-10);
  // Rank-deficient: pinv(((1,1)(1,1))) = ((1,1)(1,1)) / 4.
  expect_near(pseudoinverse(Matrix2x2(1, 1, 1, 1)), Matrix2x2(0.25, 0.25, 0.25, 0.25), 1e-12);
}

TEST(LinearAlgebra, Nullspace) {
  Matrix<double> a(3, 4);
  std::iota(a.begin(), a.end(), 1.0);  // rank 2
  auto n = nullspace(a);
  ASSERT_EQ(n.rows(), 4u);
  ASSERT_EQ(n.cols(), 2u);
  expect_near(a * n, Matrix<double>(3, 2), 1e-10);
  expect_near(n, null(a), 0);
}

TEST(LinearAlgebra, DynamicInverse) {
  Matrix<double> a = sample(5, 5);
  expect_near(a * inverse(a), identity(5), 1e-10);
  Matrix<float> f(2, 2);
  f(0, 0) = 2, f(1, 1) = 4;
  auto fi = inverse(f);
  static_assert(std::is_same_v<decltype(fi), Matrix<float>>);
  EXPECT_EQ(fi(1, 1), 0.25f);
}

TEST(LinearAlgebra, SvdComputesInTheWiderOfInputAndOutput) {
  // A nearly singular float matrix: its small singular value is lost in float precision.
  Matrix<float> a(2, 2);
  a(0, 0) = 1;
  a(0, 1) = 1;
  a(1, 0) = 1;
  a(1, 1) = 1.0001f;
  // Symmetric and positive: the singular values are the eigenvalues, in closed form (double).
  double const p = a(0, 0), q = a(0, 1), r = a(1, 1);
  double const big = (p + r) / 2 + std::sqrt((p - r) * (p - r) / 4 + q * q);
  double const small = (p * r - q * q) / big;
  Vector<double> s;
  svd(a, s);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s(0), big, 1e-14);
  EXPECT_NEAR(s(1), small, 1e-14 * big);  // float would be off by about 1e-7
  Matrix<double> u, vt;
  Vector<double> s2;
  svd(a, u, s2, vt);
  EXPECT_NEAR(s2(1), small, 1e-14 * big);
  Matrix<double> uc, vtc;
  complete_svd(a, uc, s2, vtc);
  EXPECT_NEAR(s2(1), small, 1e-14 * big);
  // All float stays float (LAPACK's sgesdd): still right to float precision.
  Vector<float> sf;
  svd(a, sf);
  EXPECT_NEAR(sf(0), big, 1e-6);
}
