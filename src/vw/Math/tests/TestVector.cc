// Tests of vw/Math/Vector.h and VectorProxy.h: construction, access, proxies, and every
// function of table 4.5 against hand-computed values.
#include <vw/Math/Vector.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <numeric>
#include <sstream>
#include <type_traits>

using namespace vw;

namespace {
template <class V> std::string str(V const& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
} // namespace

TEST(Vector, FixedConstruction) {
  Vector<float, 3> zero;
  EXPECT_EQ(zero.size(), 3u);
  EXPECT_EQ(zero(0), 0.f);
  EXPECT_EQ(zero(2), 0.f);
  Vector<float, 3> v(1, 2, 3);
  EXPECT_EQ(v(0), 1.f);
  EXPECT_EQ(v[1], 2.f);
  EXPECT_EQ(v.z(), 3.f);
  Vector4 w(1, 2, 3, 4);
  EXPECT_EQ(w.w(), 4.0);
  Vector2 two(5, 6);
  EXPECT_EQ(two.x(), 5.0);
  EXPECT_EQ(two.y(), 6.0);
  two.x() = 7;
  EXPECT_EQ(two(0), 7.0);
  float data[3] = {4, 5, 6};
  Vector<float, 3> fromMemory(data);
  data[0] = 100;  // a copy, not a view
  EXPECT_EQ(fromMemory, (Vector<float, 3>(4, 5, 6)));
  static_assert(Vector3::static_size == 3);
  static_assert(sizeof(Vector3) == 3 * sizeof(double));
}

TEST(Vector, DynamicConstruction) {
  Vector<float> empty;
  EXPECT_EQ(empty.size(), 0u);
  Vector<float> v(3);
  EXPECT_EQ(v.size(), 3u);
  EXPECT_EQ(v(1), 0.f);
  float data[4] = {1, 2, 3, 4};
  Vector<float> m(4, data);
  EXPECT_EQ(m(3), 4.f);
  for (unsigned i = 0; i < m.size(); ++i) m(i) = 0;
  EXPECT_EQ(m, Vector<float>(4));
  Vector<double> fromFixed = Vector3(1, 2, 3);
  EXPECT_EQ(fromFixed.size(), 3u);
  Vector3 fixedFromDynamic = fromFixed;
  EXPECT_EQ(fixedFromDynamic, Vector3(1, 2, 3));
  EXPECT_THROW((Vector2(Vector<double>(3))), ArgumentErr);
}

TEST(Vector, Aliases) {
  static_assert(std::is_same_v<Vector2, Vector<double, 2>>);
  static_assert(std::is_same_v<Vector3, Vector<double, 3>>);
  static_assert(std::is_same_v<Vector4, Vector<double, 4>>);
  static_assert(std::is_same_v<Vector2i, Vector<int32, 2>>);
  static_assert(std::is_same_v<Vector3f, Vector<float, 3>>);
}

TEST(Vector, SetSize) {
  Vector<int> v(3);
  v(0) = 1, v(1) = 2, v(2) = 3;
  v.set_size(5, true);
  EXPECT_EQ(str(v), "[5](1,2,3,0,0)");
  v.set_size(2, true);
  EXPECT_EQ(str(v), "[2](1,2)");
  v.set_size(4);
  EXPECT_EQ(v.size(), 4u);
  EXPECT_EQ(str(v), "[4](0,0,0,0)");
  Vector3 f;
  EXPECT_NO_THROW(f.set_size(3));
  EXPECT_THROW(f.set_size(4), ArgumentErr);
}

TEST(Vector, Iterators) {
  Vector<int> v(4);
  std::iota(v.begin(), v.end(), 10);
  EXPECT_EQ(str(v), "[4](10,11,12,13)");
  Vector3i f(3, 1, 2);
  std::sort(f.begin(), f.end());
  EXPECT_EQ(f, Vector3i(1, 2, 3));
  EXPECT_EQ(std::accumulate(f.begin(), f.end(), 0), 6);
  Vector3i const& cf = f;
  EXPECT_EQ(*(cf.end() - 1), 3);
}

TEST(Vector, Stream) {
  EXPECT_EQ(str(Vector<float, 3>(1, 2, 3)), "[3](1,2,3)");
  EXPECT_EQ(str(Vector<double>()), "[0]()");
  EXPECT_EQ(str(Vector<uint8, 2>(7, 200)), "[2](7,200)");
  EXPECT_EQ(str(Vector2(0.5, -1.25)), "[2](0.5,-1.25)");
}

TEST(Vector, Equality) {
  EXPECT_TRUE(Vector3(1, 2, 3) == Vector3(1, 2, 3));
  EXPECT_TRUE(Vector3(1, 2, 3) != Vector3(1, 2, 4));
  EXPECT_TRUE(Vector3(1, 2, 3) == Vector3i(1, 2, 3));
  EXPECT_FALSE(Vector<double>(2) == Vector<double>(3));
}

TEST(Vector, Proxy) {
  float data[10] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  VectorProxy<float> p1(10, data);
  VectorProxy<float, 10> p2(data);
  EXPECT_EQ(p1.size(), 10u);
  EXPECT_EQ(p2.size(), 10u);
  EXPECT_EQ(p1(3), 3.f);
  p2[3] = 33;
  EXPECT_EQ(data[3], 33.f);
  EXPECT_EQ(p1(3), 33.f);
  EXPECT_EQ(str(VectorProxy<float, 3>(data + 4)), "[3](4,5,6)");
  // Strided: every other element.
  VectorProxy<float> even(5, data, 2);
  EXPECT_EQ(str(even), "[5](0,2,4,6,8)");
  even = Vector<float>(5);
  EXPECT_EQ(data[2], 0.f);
  EXPECT_EQ(data[3], 33.f);
  EXPECT_THROW(even = Vector3f(1, 2, 3), ArgumentErr);
  EXPECT_THROW(p1.set_size(3), ArgumentErr);
  // Assigning one proxy to another copies elements; it does not rebind.
  float other[3] = {7, 8, 9};
  VectorProxy<float, 3> a(data), b(other);
  a = b;
  EXPECT_EQ(data[0], 7.f);
  EXPECT_EQ(a.data(), data);
  // Proxies work in arithmetic like vectors.
  EXPECT_EQ(a + b, Vector3f(14, 16, 18));
  EXPECT_EQ(norm_1(b), 24.f);
  // Iteration.
  float total = 0;
  for (float x : VectorProxy<float, 3>(other)) total += x;
  EXPECT_EQ(total, 24.f);
  VectorProxy<const float, 3> ro(other);
  EXPECT_EQ(ro(2), 9.f);
  static_assert(!WritableVectorLike<VectorProxy<const float, 3>>);
  static_assert(WritableVectorLike<VectorProxy<float, 3>>);
}

TEST(Vector, Subvector) {
  Vector<double> v(10);
  for (unsigned i = 0; i < 10; ++i) v(i) = i;
  Vector<double, 3> s = subvector(v, 5, 3);
  EXPECT_EQ(s, Vector3(5, 6, 7));
  Vector2 w(1, 2);
  subvector(w, 0, 1) = Vector<double>(1, &w(1));
  EXPECT_EQ(w, Vector2(2, 2));
  Vector3 u(1, 2, 3);
  subvector(u, 1, 2) = Vector2(7, 8);
  EXPECT_EQ(u, Vector3(1, 7, 8));
  subvector(u, 0, 2) += Vector2(10, 10);
  EXPECT_EQ(u, Vector3(11, 17, 8));
  subvector(u, 1, 2) *= 2;
  EXPECT_EQ(u, Vector3(11, 34, 16));
  // Overlapping source and destination behave as if the source were copied first.
  Vector<int> o(5);
  for (int i = 0; i < 5; ++i) o(i) = i + 1;
  subvector(o, 1, 4) = subvector(o, 0, 4);
  EXPECT_EQ(str(o), "[5](1,1,2,3,4)");
  subvector(o, 0, 4) += subvector(o, 1, 4);
  EXPECT_EQ(str(o), "[5](2,3,5,7,4)");
  // Subvector of a subvector, of a const vector.
  Vector<double> const& cv = v;
  auto inner = subvector(subvector(cv, 2, 6), 1, 2);
  EXPECT_EQ(inner, Vector2(3, 4));
  static_assert(!WritableVectorLike<decltype(inner)>);
  EXPECT_THROW(subvector(v, 8, 3), ArgumentErr);
  EXPECT_THROW(subvector(v, 11, 0), ArgumentErr);
  EXPECT_NO_THROW(subvector(v, 10, 0));
  // Self-assignment from a view of itself (dynamic resize).
  v = subvector(v, 2, 3);
  EXPECT_EQ(v, Vector3(2, 3, 4));
}

TEST(Vector, Arithmetic) {
  Vector3 a(1, 2, 3), b(4, 6, 8);
  EXPECT_EQ(-a, Vector3(-1, -2, -3));
  EXPECT_EQ(a + b, Vector3(5, 8, 11));
  EXPECT_EQ(b - a, Vector3(3, 4, 5));
  EXPECT_EQ(a * 2, Vector3(2, 4, 6));
  EXPECT_EQ(2 * a, Vector3(2, 4, 6));
  EXPECT_EQ(b / 2, Vector3(2, 3, 4));
  Vector3 c = a;
  c += b;
  EXPECT_EQ(c, Vector3(5, 8, 11));
  c -= a;
  EXPECT_EQ(c, b);
  c *= 0.5;
  EXPECT_EQ(c, Vector3(2, 3, 4));
  c /= 2;
  EXPECT_EQ(c, Vector3(1, 1.5, 2));
  // Fixed size is propagated to results.
  static_assert(std::is_same_v<decltype(a + Vector<double>(3)), Vector3>);
  static_assert(std::is_same_v<decltype(Vector<double>(3) + a), Vector3>);
  static_assert(std::is_same_v<decltype(Vector<double>(3) + Vector<double>(3)), Vector<double>>);
  // Dynamic size mismatches throw.
  EXPECT_THROW(Vector<double>(2) + Vector<double>(3), ArgumentErr);
  EXPECT_THROW(a + Vector<double>(2), ArgumentErr);
  Vector<double> d(2);
  EXPECT_THROW(d += Vector<double>(3), ArgumentErr);
}

TEST(Vector, MixedTypes) {
  Vector3i i(1, 2, 3);
  Vector3f f(0.5f, 0.5f, 0.5f);
  auto s = i + f;
  static_assert(std::is_same_v<decltype(s), Vector3f>);
  EXPECT_EQ(s, Vector3f(1.5f, 2.5f, 3.5f));
  auto p = i * 0.5;
  static_assert(std::is_same_v<decltype(p), Vector3>);
  EXPECT_EQ(p, Vector3(0.5, 1, 1.5));
  Vector<uint8, 2> small(200, 100);
  auto wide = small + small;  // uint8 + uint8 is int: no wraparound
  static_assert(std::is_same_v<decltype(wide)::value_type, int>);
  EXPECT_EQ(wide, Vector2i(400, 200));
  auto z = Vector2(1, 2) * std::complex<double>(0, 1);
  static_assert(std::is_same_v<decltype(z)::value_type, std::complex<double>>);
  EXPECT_EQ(z(1), std::complex<double>(0, 2));
}

TEST(Vector, ElemFunctions) {
  Vector3 a(1, 2, 4), b(2, 4, 8);
  EXPECT_EQ(elem_sum(a, b), Vector3(3, 6, 12));
  EXPECT_EQ(elem_sum(a, 1), Vector3(2, 3, 5));
  EXPECT_EQ(elem_sum(1, a), Vector3(2, 3, 5));
  EXPECT_EQ(elem_diff(b, a), Vector3(1, 2, 4));
  EXPECT_EQ(elem_diff(a, 1), Vector3(0, 1, 3));
  EXPECT_EQ(elem_diff(10, a), Vector3(9, 8, 6));
  EXPECT_EQ(elem_prod(a, b), Vector3(2, 8, 32));
  EXPECT_EQ(elem_prod(a, 3), Vector3(3, 6, 12));
  EXPECT_EQ(elem_prod(3, a), Vector3(3, 6, 12));
  EXPECT_EQ(elem_quot(b, a), Vector3(2, 2, 2));
  EXPECT_EQ(elem_quot(a, 2), Vector3(0.5, 1, 2));
  EXPECT_EQ(elem_quot(8, a), Vector3(8, 4, 2));
  EXPECT_THROW(elem_prod(Vector<double>(2), Vector<double>(3)), ArgumentErr);
  EXPECT_THROW(elem_quot(Vector<double>(2), Vector<double>(3)), ArgumentErr);
}

TEST(Vector, Norms) {
  Vector3 v(3, -4, 12);
  EXPECT_EQ(norm_1(v), 19.0);
  EXPECT_EQ(norm_2(v), 13.0);
  EXPECT_EQ(norm_2_sqr(v), 169.0);
  EXPECT_EQ(norm_inf(v), 12.0);
  EXPECT_EQ(sum(v), 11.0);
  EXPECT_EQ(prod(v), -144.0);
  Vector3i iv(3, -4, 0);
  EXPECT_EQ(norm_1(iv), 7);
  EXPECT_EQ(norm_2(iv), 5.0);  // double for integer vectors
  static_assert(std::is_same_v<decltype(norm_2(iv)), double>);
  static_assert(std::is_same_v<decltype(norm_2(Vector3f())), float>);
  EXPECT_EQ(sum(Vector<uint8, 3>(200, 200, 200)), 600);
  EXPECT_EQ(prod(Vector<double>()), 1.0);
  EXPECT_EQ(sum(Vector<double>()), 0.0);
  Vector<std::complex<double>> c(1);
  c(0) = {3, 4};
  EXPECT_EQ(norm_2(c), 5.0);
  EXPECT_EQ(norm_1(c), 5.0);
}

TEST(Vector, Normalize) {
  Vector3 n = normalize(Vector3(3, 0, 4));
  EXPECT_DOUBLE_EQ(n(0), 0.6);
  EXPECT_DOUBLE_EQ(n(1), 0.0);
  EXPECT_DOUBLE_EQ(n(2), 0.8);
  EXPECT_NEAR(norm_2(normalize(Vector3(1, 2, 3))), 1.0, 1e-15);
  EXPECT_EQ(normalize(Vector3()), Vector3());  // zero stays zero, no NaN
  auto ni = normalize(Vector2i(0, 5));
  static_assert(std::is_same_v<decltype(ni), Vector2>);
  EXPECT_EQ(ni, Vector2(0, 1));
}

TEST(Vector, DotAndCross) {
  Vector3 a(1, 2, 3), b(4, 5, 6);
  EXPECT_EQ(dot_prod(a, b), 32.0);
  EXPECT_EQ(cross_prod(a, b), Vector3(-3, 6, -3));
  EXPECT_EQ(cross_prod(Vector3(1, 0, 0), Vector3(0, 1, 0)), Vector3(0, 0, 1));
  EXPECT_EQ(dot_prod(Vector2i(1, 2), Vector2(0.5, 0.25)), 1.0);
  Vector<double> d(3);
  d(0) = 4, d(1) = 5, d(2) = 6;
  EXPECT_EQ(cross_prod(a, d), Vector3(-3, 6, -3));
  EXPECT_THROW(cross_prod(Vector<double>(2), Vector<double>(2)), ArgumentErr);
  EXPECT_THROW(dot_prod(Vector<double>(2), Vector<double>(3)), ArgumentErr);
}
