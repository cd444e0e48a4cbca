// Tests of vw/Math/Matrix.h and MatrixProxy.h: construction, access, views, and every
// function of table 4.6 against hand-computed values.
#include <vw/Math/Matrix.h>

#include <gtest/gtest.h>

#include "MatrixExpect.h"

#include <numeric>
#include <sstream>
#include <type_traits>
#include <vector>

using namespace vw;

namespace {
template <class M> std::string str(M const& m) {
  std::ostringstream os;
  os << m;
  return os.str();
}
using vw::test::expect_near;
} // namespace

TEST(Matrix, Construction) {
  Matrix<float> m1(3, 3);
  Matrix<float, 3, 3> m2;
  EXPECT_EQ(m1.rows(), 3u);
  EXPECT_EQ(m1.cols(), 3u);
  EXPECT_EQ(m2.rows(), 3u);
  EXPECT_EQ(m1(2, 2), 0.f);
  EXPECT_EQ(m2(1, 2), 0.f);
  float data[4] = {1, 2, 3, 4};
  Matrix<float> d(2, 2, data);
  Matrix<float, 2, 2> f(data);
  EXPECT_EQ(d(0, 1), 2.f);
  EXPECT_EQ(d(1, 0), 3.f);
  EXPECT_EQ(f[1][1], 4.f);
  EXPECT_EQ(d, f);
  d(0, 0) = 9;
  d[1][0] = 8;
  EXPECT_EQ(str(d), "[2,2]((9,2)(8,4))");
  Matrix2x2 v(1, 2, 3, 4);
  EXPECT_EQ(v(1, 0), 3.0);
  Matrix<double> dyn = v;
  EXPECT_EQ(dyn.rows(), 2u);
  Matrix2x2 back = dyn;
  EXPECT_EQ(back, v);
  EXPECT_THROW((Matrix3x3(dyn)), ArgumentErr);
  static_assert(std::is_same_v<Matrix3x3, Matrix<double, 3, 3>>);
  static_assert(std::is_same_v<Matrix4x4f, Matrix<float, 4, 4>>);
  static_assert(sizeof(Matrix3x3) == 9 * sizeof(double));
}

TEST(Matrix, Stream) {
  double data[4] = {1, 2, 3, 4};
  Matrix2x2 m(data);
  EXPECT_EQ(str(m), "[2,2]((1,2)(3,4))");
  EXPECT_EQ(str(Matrix<int>(2, 3)), "[2,3]((0,0,0)(0,0,0))");
  EXPECT_EQ(str(Matrix<int>()), "[0,0]()");
}

TEST(Matrix, SetSizeAndIdentity) {
  Matrix<int> m(2, 2);
  m(0, 0) = 1, m(0, 1) = 2, m(1, 0) = 3, m(1, 1) = 4;
  m.set_size(3, 3, true);
  EXPECT_EQ(str(m), "[3,3]((1,2,0)(3,4,0)(0,0,0))");
  m.set_size(1, 2, true);
  EXPECT_EQ(str(m), "[1,2]((1,2))");
  m.set_size(2, 2);
  EXPECT_EQ(str(m), "[2,2]((0,0)(0,0))");
  Matrix<float> id(3, 3);
  id.set_identity();
  EXPECT_EQ(str(id), "[3,3]((1,0,0)(0,1,0)(0,0,1))");
  Matrix<float> rect(2, 3);
  EXPECT_THROW(rect.set_identity(), ArgumentErr);
  Matrix2x2 f;
  f.set_identity();
  EXPECT_EQ(f, Matrix2x2(1, 0, 0, 1));
  EXPECT_NO_THROW(f.set_size(2, 2));
  EXPECT_THROW(f.set_size(3, 2), ArgumentErr);
}

TEST(Matrix, Iterators) {
  Matrix<int> m(2, 3);
  std::iota(m.begin(), m.end(), 1);
  EXPECT_EQ(str(m), "[2,3]((1,2,3)(4,5,6))");
  std::vector<int> out(m.begin(), m.end());
  EXPECT_EQ(out, (std::vector<int>{1, 2, 3, 4, 5, 6}));
  // A proxy's iterator skips the rest of each row of the underlying matrix.
  auto block = submatrix(m, 0, 1, 2, 2);
  std::vector<int> bout(block.begin(), block.end());
  EXPECT_EQ(bout, (std::vector<int>{2, 3, 5, 6}));
}

TEST(Matrix, Proxy) {
  float data[4] = {1, 2, 3, 4};
  MatrixProxy<float> m1(2, 2, data);
  MatrixProxy<float, 2, 2> m2(data);
  EXPECT_EQ(m1(1, 0), 3.f);
  m2(1, 0) = 30;
  EXPECT_EQ(data[2], 30.f);
  EXPECT_EQ(m1[1][0], 30.f);
  m1 = Matrix2x2f(5, 6, 7, 8);
  EXPECT_EQ(data[3], 8.f);
  EXPECT_THROW(m1 = Matrix<float>(3, 3), ArgumentErr);
  EXPECT_EQ(str(m2 * 2), "[2,2]((10,12)(14,16))");
}

TEST(Matrix, SelectRowCol) {
  Matrix<float> m(3, 3);
  std::iota(m.begin(), m.end(), 1);
  Vector<float> first_row = select_row(m, 1);
  EXPECT_EQ(first_row, Vector3f(4, 5, 6));
  EXPECT_EQ(select_col(m, 0), Vector3f(1, 4, 7));
  select_col(m, 2) = Vector3(1, 2, 3);
  EXPECT_EQ(str(m), "[3,3]((1,2,1)(4,5,2)(7,8,3))");
  select_row(m, 0) = Vector3(0, 0, 0);
  EXPECT_EQ(str(m), "[3,3]((0,0,0)(4,5,2)(7,8,3))");
  select_col(m, 1) *= 2;
  EXPECT_EQ(str(m), "[3,3]((0,0,0)(4,10,2)(7,16,3))");
  Matrix3x3 f(1, 2, 3, 4, 5, 6, 7, 8, 9);
  auto c = select_col(f, 1);
  static_assert(decltype(c)::static_size == 3);
  EXPECT_EQ(c, Vector3(2, 5, 8));
  Matrix3x3 const& cf = f;
  static_assert(!WritableVectorLike<decltype(select_row(cf, 0))>);
  EXPECT_THROW(select_row(m, 3), ArgumentErr);
  EXPECT_THROW(select_col(m, 3), ArgumentErr);
  // A column of a submatrix has the parent's row stride.
  EXPECT_EQ(select_col(submatrix(f, 1, 1, 2, 2), 1), Vector2(6, 9));
}

TEST(Matrix, Submatrix) {
  Matrix<int> m(4, 4);
  std::iota(m.begin(), m.end(), 0);
  Matrix<int> block = submatrix(m, 1, 2, 2, 2);
  EXPECT_EQ(str(block), "[2,2]((6,7)(10,11))");
  submatrix(m, 0, 0, 2, 2) = Matrix<int>(2, 2);
  EXPECT_EQ(str(m), "[4,4]((0,0,2,3)(0,0,6,7)(8,9,10,11)(12,13,14,15))");
  submatrix(m, 2, 2, 2, 2) += Matrix2x2(1, 1, 1, 1);
  EXPECT_EQ(m(3, 3), 16);
  // Overlapping copy within the same matrix goes through a temporary.
  submatrix(m, 0, 1, 4, 3) = submatrix(m, 0, 0, 4, 3);
  EXPECT_EQ(str(m), "[4,4]((0,0,0,2)(0,0,0,6)(8,8,9,11)(12,12,13,15))");
  EXPECT_EQ(submatrix(submatrix(m, 1, 1, 3, 3), 1, 1, 2, 2)(1, 1), 15);
  EXPECT_THROW(submatrix(m, 3, 3, 2, 1), ArgumentErr);
}

TEST(Matrix, Arithmetic) {
  Matrix2x2 a(1, 2, 3, 4), b(5, 6, 7, 8);
  EXPECT_EQ(-a, Matrix2x2(-1, -2, -3, -4));
  EXPECT_EQ(a + b, Matrix2x2(6, 8, 10, 12));
  EXPECT_EQ(b - a, Matrix2x2(4, 4, 4, 4));
  EXPECT_EQ(a * 2, Matrix2x2(2, 4, 6, 8));
  EXPECT_EQ(2 * a, Matrix2x2(2, 4, 6, 8));
  EXPECT_EQ(b / 2, Matrix2x2(2.5, 3, 3.5, 4));
  Matrix2x2 c = a;
  c += b;
  EXPECT_EQ(c, Matrix2x2(6, 8, 10, 12));
  c -= b;
  EXPECT_EQ(c, a);
  c *= 3;
  EXPECT_EQ(c, Matrix2x2(3, 6, 9, 12));
  c /= 3;
  EXPECT_EQ(c, a);
  EXPECT_THROW(Matrix<double>(2, 2) + Matrix<double>(2, 3), ArgumentErr);
  Matrix<double> d(2, 2);
  EXPECT_THROW(d -= Matrix<double>(3, 2), ArgumentErr);
  static_assert(std::is_same_v<decltype(a + Matrix<double>(2, 2)), Matrix2x2>);
  static_assert(std::is_same_v<decltype(Matrix<int>(2, 2) * 0.5), Matrix<double>>);
  EXPECT_TRUE(a != b);
  EXPECT_FALSE(Matrix<double>(2, 2) == Matrix<double>(2, 3));
}

TEST(Matrix, Products) {
  Matrix2x2 a(1, 2, 3, 4), b(5, 6, 7, 8);
  EXPECT_EQ(a * b, Matrix2x2(19, 22, 43, 50));
  Matrix<double> r(2, 3);
  std::iota(r.begin(), r.end(), 1);  // ((1,2,3)(4,5,6))
  EXPECT_EQ(str(a * r), "[2,3]((9,12,15)(19,26,33))");
  EXPECT_EQ(a * Vector2(1, 1), Vector2(3, 7));
  EXPECT_EQ(Vector2(1, 1) * a, Vector2(4, 6));
  EXPECT_EQ(str(r * Vector3(1, 0, -1)), "[2](-2,-2)");
  EXPECT_EQ(str(Vector2(1, -1) * r), "[3](-3,-3,-3)");
  static_assert(std::is_same_v<decltype(a * b), Matrix2x2>);
  static_assert(std::is_same_v<decltype(a * Vector2()), Vector2>);
  EXPECT_THROW(r * a, ArgumentErr);
  EXPECT_THROW(r * Vector2(), ArgumentErr);
  EXPECT_THROW(Vector3() * r, ArgumentErr);
  Matrix2x2 c = a;
  c *= b;
  EXPECT_EQ(c, a * b);
  // Mixed element types.
  Matrix<int, 2, 2> ai(1, 2, 3, 4);
  auto half = ai * Vector2f(0.5f, 0.5f);
  static_assert(std::is_same_v<decltype(half), Vector2f>);
  EXPECT_EQ(half, Vector2f(1.5f, 3.5f));
}

TEST(Matrix, ElemFunctions) {
  Matrix2x2 a(1, 2, 4, 8), b(2, 4, 8, 16);
  EXPECT_EQ(elem_sum(a, b), Matrix2x2(3, 6, 12, 24));
  EXPECT_EQ(elem_sum(a, 1), Matrix2x2(2, 3, 5, 9));
  EXPECT_EQ(elem_sum(1, a), Matrix2x2(2, 3, 5, 9));
  EXPECT_EQ(elem_diff(b, a), a);
  EXPECT_EQ(elem_diff(a, 1), Matrix2x2(0, 1, 3, 7));
  EXPECT_EQ(elem_diff(10, a), Matrix2x2(9, 8, 6, 2));
  EXPECT_EQ(elem_prod(a, b), Matrix2x2(2, 8, 32, 128));
  EXPECT_EQ(elem_prod(a, 2), b);
  EXPECT_EQ(elem_prod(2, a), b);
  EXPECT_EQ(elem_quot(b, a), Matrix2x2(2, 2, 2, 2));
  EXPECT_EQ(elem_quot(b, 2), a);
  EXPECT_EQ(elem_quot(8, a), Matrix2x2(8, 4, 2, 1));
  EXPECT_THROW(elem_prod(Matrix<double>(2, 2), Matrix<double>(1, 2)), ArgumentErr);
}

TEST(Matrix, Norms) {
  Matrix2x2 a(1, -2, 3, 4);
  EXPECT_EQ(norm_1(a), 6.0);    // column sums |1|+|3|, |-2|+|4|
  EXPECT_EQ(norm_inf(a), 7.0);  // row sums 3, 7
  EXPECT_DOUBLE_EQ(norm_frobenius(a), std::sqrt(30.0));
  EXPECT_NEAR(norm_2(Matrix2x2(3, 0, 0, -5)), 5.0, 1e-12);
  // ((1,2)(3,4)): sigma_max = sqrt(15 + sqrt(221)).
  EXPECT_NEAR(norm_2(Matrix2x2(1, 2, 3, 4)), std::sqrt(15 + std::sqrt(221.0)), 1e-12);
  EXPECT_NEAR(norm_2(Matrix<float>(2, 3)), 0.0, 0.0);
  EXPECT_EQ(sum(a), 6.0);
  EXPECT_EQ(prod(a), -24.0);
  EXPECT_EQ(trace(a), 5.0);
  EXPECT_THROW(trace(Matrix<double>(2, 3)), ArgumentErr);
}

TEST(Matrix, Transpose) {
  Matrix<int> r(2, 3);
  std::iota(r.begin(), r.end(), 1);
  EXPECT_EQ(str(transpose(r)), "[3,2]((1,4)(2,5)(3,6))");
  Matrix<double, 2, 3> f(1, 2, 3, 4, 5, 6);
  auto t = transpose(f);
  static_assert(std::is_same_v<decltype(t), Matrix<double, 3, 2>>);
  EXPECT_EQ(t(2, 1), 6.0);
  EXPECT_EQ(transpose(transpose(f)), f);
}

TEST(Matrix, Inverse) {
  Matrix2x2 a(4, 7, 2, 6);
  expect_near(inverse(a), Matrix2x2(0.6, -0.7, -0.2, 0.4), 1e-15);
  Matrix3x3 b(2, 0, 0, 0, 4, 0, 0, 0, 8);
  expect_near(inverse(b), Matrix3x3(0.5, 0, 0, 0, 0.25, 0, 0, 0, 0.125), 1e-15);
  Matrix3x3 c(1, 2, 3, 0, 1, 4, 5, 6, 0);
  expect_near(inverse(c), Matrix3x3(-24, 18, 5, 20, -15, -4, -5, 4, 1), 1e-12);
  Matrix4x4 d(1, 2, 0, 0, 3, 4, 0, 0, 0, 0, 2, 0, 0, 0, 0, 4);
  expect_near(inverse(d), Matrix4x4(-2, 1, 0, 0, 1.5, -0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.25),
              1e-12);
  Matrix<double> dyn = c;
  expect_near(inverse(dyn), Matrix3x3(-24, 18, 5, 20, -15, -4, -5, 4, 1), 1e-12);
  Matrix<double> id(3, 3);
  id.set_identity();
  expect_near(dyn * inverse(dyn), id, 1e-12);
  Matrix2x2f fa(4, 7, 2, 6);
  static_assert(std::is_same_v<decltype(inverse(fa)), Matrix2x2f>);
  EXPECT_THROW(inverse(Matrix2x2(1, 2, 2, 4)), MathErr);
  EXPECT_THROW(inverse(Matrix3x3(1, 2, 3, 2, 4, 6, 0, 0, 1)), MathErr);
  EXPECT_THROW(inverse(Matrix<double>(3, 3)), MathErr);
  EXPECT_THROW(inverse(Matrix<double>(2, 3)), ArgumentErr);
}

TEST(Matrix, Null) {
  // Rank 1: the null space is 2-dimensional.
  Matrix<double, 2, 3> a(1, 2, 3, 2, 4, 6);
  auto n = null(a);
  ASSERT_EQ(n.rows(), 3u);
  ASSERT_EQ(n.cols(), 2u);
  expect_near(a * n, Matrix<double>(2, 2), 1e-12);
  expect_near(transpose(n) * n, Matrix2x2(1, 0, 0, 1), 1e-12);
  // Full rank: empty null space.
  EXPECT_EQ(null(Matrix2x2(1, 0, 0, 1)).cols(), 0u);
  // A 3x3 of rank 2: null space spanned by (1,-2,1).
  Matrix3x3 b(1, 2, 3, 4, 5, 6, 7, 8, 9);
  auto nb = null(b);
  ASSERT_EQ(nb.cols(), 1u);
  Vector3 x = select_col(nb, 0);
  expect_near(b * nb, Matrix<double>(3, 1), 1e-12);
  EXPECT_NEAR(std::abs(dot_prod(normalize(x), normalize(Vector3(1, -2, 1)))), 1.0, 1e-12);
  // A tolerance above the smallest nonzero singular value widens the null space.
  EXPECT_EQ(null(Matrix2x2(1, 0, 0, 1e-9), 1e-6).cols(), 1u);
}
