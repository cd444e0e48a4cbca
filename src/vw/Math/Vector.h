// Vector<T,N>: a mathematical vector of fixed size N, or of run-time size when N is 0, and
// the vector functions of table 4.5 (arithmetic, elem_*, norms, dot and cross products).
// The functions take any VectorLike (Vector, VectorProxy, subvector) and return a Vector
// whose size is static when either operand's is.
#ifndef VW_MATH_VECTOR_H
#define VW_MATH_VECTOR_H

#include <vw/Core/Exception.h>
#include <vw/FundamentalTypes.h>
#include <vw/Math/VectorConcepts.h>
#include <vw/Math/VectorProxy.h>
#include <vw/TypeDeduction.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <ostream>
#include <type_traits>
#include <vector>

namespace vw::math {

/// Two vector types whose compile-time sizes do not contradict each other.
template <class A, class B>
concept SizeCompatible =
    static_size_v<A> == 0 || static_size_v<B> == 0 || static_size_v<A> == static_size_v<B>;

// ---- Fixed size -------------------------------------------------------------------------

/// A vector of N elements stored in place; zero-initialized by default.
template <class T, std::size_t N = 0> class Vector {
public:
  using value_type = T;
  using reference = T&;
  using const_reference = T const&;
  using iterator = T*;
  using const_iterator = T const*;
  static constexpr std::size_t static_size = N;

  constexpr Vector() : m_data{} {}
  /// Internal: storage left uninitialized for a result about to be filled in.
  explicit Vector(detail::NoInit) {}

  /// Up to four element values: Vector3(1, 2, 3).
  template <class... A>
    requires(sizeof...(A) == N && N <= 4 && (std::is_convertible_v<A, T> && ...))
  constexpr Vector(A... values) : m_data{static_cast<T>(values)...} {}

  /// Copies N elements from memory.
  explicit Vector(T const* data) { std::copy(data, data + N, m_data); }

  /// From any vector of a compatible size (checked at run time when it is dynamic).
  template <VectorLike V>
    requires SizeCompatible<Vector, V>
  Vector(V const& v) {
    check_size(v.size());
    for (std::size_t i = 0; i < N; ++i) m_data[i] = static_cast<T>(v(i));
  }

  Vector(Vector const&) = default;
  Vector& operator=(Vector const&) = default;

  template <VectorLike V>
    requires SizeCompatible<Vector, V>
  Vector& operator=(V const& v) {
    detail::assign_elements(*this, v);
    return *this;
  }

  static constexpr std::size_t size() { return N; }
  /// A fixed-size vector cannot change size; only n == N is accepted.
  void set_size(std::size_t n, bool /*preserve*/ = false) { check_size(n); }

  constexpr T& operator()(std::size_t i) { return m_data[i]; }
  constexpr T const& operator()(std::size_t i) const { return m_data[i]; }
  constexpr T& operator[](std::size_t i) { return m_data[i]; }
  constexpr T const& operator[](std::size_t i) const { return m_data[i]; }

  constexpr T& x() requires(N >= 1) { return m_data[0]; }
  constexpr T& y() requires(N >= 2) { return m_data[1]; }
  constexpr T& z() requires(N >= 3) { return m_data[2]; }
  constexpr T& w() requires(N >= 4) { return m_data[3]; }
  constexpr T const& x() const requires(N >= 1) { return m_data[0]; }
  constexpr T const& y() const requires(N >= 2) { return m_data[1]; }
  constexpr T const& z() const requires(N >= 3) { return m_data[2]; }
  constexpr T const& w() const requires(N >= 4) { return m_data[3]; }

  T* data() { return m_data; }
  T const* data() const { return m_data; }
  static constexpr std::ptrdiff_t stride() { return 1; }

  iterator begin() { return m_data; }
  iterator end() { return m_data + N; }
  const_iterator begin() const { return m_data; }
  const_iterator end() const { return m_data + N; }

private:
  static void check_size(std::size_t n) {
    if (n != N) vw_throw(ArgumentErr() << "Vector of fixed size " << N << " given size " << n);
  }
  T m_data[N];
};

// ---- Dynamic size -----------------------------------------------------------------------

/// A vector whose size is chosen at run time, stored on the heap.
template <class T> class Vector<T, 0> {
public:
  using value_type = T;
  using reference = T&;
  using const_reference = T const&;
  using iterator = T*;
  using const_iterator = T const*;
  static constexpr std::size_t static_size = 0;

  Vector() = default;
  /// n zeros.
  explicit Vector(std::size_t n) : m_data(n) {}
  /// Copies n elements from memory.
  Vector(std::size_t n, T const* data) : m_data(data, data + n) {}

  template <VectorLike V> Vector(V const& v) : m_data(v.size()) {
    for (std::size_t i = 0; i < m_data.size(); ++i) m_data[i] = static_cast<T>(v(i));
  }

  Vector(Vector const&) = default;
  Vector(Vector&&) noexcept = default;
  Vector& operator=(Vector const&) = default;
  Vector& operator=(Vector&&) noexcept = default;

  /// Takes the size of v. Copies first, so v may view this vector's own memory.
  template <VectorLike V> Vector& operator=(V const& v) {
    Vector tmp(v);
    m_data.swap(tmp.m_data);
    return *this;
  }

  std::size_t size() const { return m_data.size(); }
  /// Resizes to n; with preserve the first min(n, size()) elements are kept, and in any
  /// case the other elements are zero.
  void set_size(std::size_t n, bool preserve = false) {
    if (preserve) m_data.resize(n);
    else m_data.assign(n, T());
  }

  T& operator()(std::size_t i) { return m_data[i]; }
  T const& operator()(std::size_t i) const { return m_data[i]; }
  T& operator[](std::size_t i) { return m_data[i]; }
  T const& operator[](std::size_t i) const { return m_data[i]; }

  T* data() { return m_data.data(); }
  T const* data() const { return m_data.data(); }
  static constexpr std::ptrdiff_t stride() { return 1; }

  iterator begin() { return m_data.data(); }
  iterator end() { return m_data.data() + m_data.size(); }
  const_iterator begin() const { return m_data.data(); }
  const_iterator end() const { return m_data.data() + m_data.size(); }

private:
  std::vector<T> m_data;
};

using Vector2 = Vector<double, 2>;
using Vector3 = Vector<double, 3>;
using Vector4 = Vector<double, 4>;
using Vector2f = Vector<float, 2>;
using Vector3f = Vector<float, 3>;
using Vector4f = Vector<float, 4>;
using Vector2i = Vector<int32, 2>;
using Vector3i = Vector<int32, 3>;
using Vector4i = Vector<int32, 4>;
using Vector2u = Vector<uint32, 2>;
using Vector3u = Vector<uint32, 3>;

// ---- Element-wise machinery -----------------------------------------------------------

namespace detail {

struct Add {
  template <class X, class Y> constexpr SumType_t<X, Y> operator()(X const& x, Y const& y) const {
    return x + y;
  }
};
struct Sub {
  template <class X, class Y>
  constexpr DifferenceType_t<X, Y> operator()(X const& x, Y const& y) const {
    return x - y;
  }
};
struct Mul {
  template <class X, class Y>
  constexpr ProductType_t<X, Y> operator()(X const& x, Y const& y) const {
    return x * y;
  }
};
struct Div {
  template <class X, class Y>
  constexpr QuotientType_t<X, Y> operator()(X const& x, Y const& y) const {
    return x / y;
  }
};

/// |x| for any scalar: unsigned values are their own magnitude, complex ones give a real.
template <class T> auto abs_value(T const& x) {
  if constexpr (std::is_unsigned_v<T>) return x;
  else if constexpr (std::is_integral_v<T>) return x < 0 ? -x : x;
  else return std::abs(x);
}
/// |x|^2 (std::norm for complex numbers).
template <class T> auto abs_sqr(T const& x) {
  if constexpr (IsComplex_v<T>) return std::norm(x);
  else return x * x;
}

/// The result vector of an operation: fixed N when known, else n elements. (Zeroing a fixed
/// result costs nothing: the stores are dead once every element is written, and the
/// optimizer drops them. Leaving it uninitialized only made GCC warn.)
template <class R, std::size_t N> Vector<R, N> make_vector(std::size_t n) {
  if constexpr (N != 0) return Vector<R, N>();
  else return Vector<R>(n);
}

template <class A, class B> void check_sizes(A const& a, B const& b, char const* what) {
  if constexpr (static_size_v<A> == 0 || static_size_v<B> == 0) {
    if (a.size() != b.size())
      vw_throw(ArgumentErr() << what << ": vector sizes differ (" << a.size() << " and "
                             << b.size() << ")");
  }
}

/// r(i) = f(a(i), b(i)).
template <class A, class B, class F> auto zip(A const& a, B const& b, F f, char const* what) {
  check_sizes(a, b, what);
  constexpr std::size_t N = common_static_size<A, B>();
  using R = std::remove_cvref_t<decltype(f(a(0), b(0)))>;
  auto r = make_vector<R, N>(a.size());
  const std::size_t n = N != 0 ? N : a.size();
  for (std::size_t i = 0; i < n; ++i) r(i) = f(a(i), b(i));
  return r;
}

/// r(i) = f(a(i)).
template <class A, class F> auto map(A const& a, F f) {
  constexpr std::size_t N = static_size_v<A>;
  using R = std::remove_cvref_t<decltype(f(a(0)))>;
  auto r = make_vector<R, N>(a.size());
  const std::size_t n = N != 0 ? N : a.size();
  for (std::size_t i = 0; i < n; ++i) r(i) = f(a(i));
  return r;
}

/// a(i) = f(a(i), b(i)) in place; through a temporary when b views a's memory shifted.
template <class A, class B, class F> void zip_assign(A& a, B const& b, F f, char const* what) {
  check_sizes(a, b, what);
  if (overlaps(a, b)) {
    Vector<vector_value_t<B>, static_size_v<B>> tmp(b);
    for (std::size_t i = 0; i < a.size(); ++i) a(i) = f(a(i), tmp(i));
  } else {
    constexpr std::size_t N = common_static_size<A, B>();
    const std::size_t n = N != 0 ? N : a.size();
    for (std::size_t i = 0; i < n; ++i) a(i) = f(a(i), b(i));
  }
}

} // namespace detail

// ---- Operators ---------------------------------------------------------------------------

template <VectorLike V> auto operator-(V const& v) {
  return detail::map(v, [](auto const& x) { return -x; });
}
template <VectorLike A, VectorLike B>
  requires SizeCompatible<A, B>
auto operator+(A const& a, B const& b) {
  return detail::zip(a, b, detail::Add{}, "operator+");
}
template <VectorLike A, VectorLike B>
  requires SizeCompatible<A, B>
auto operator-(A const& a, B const& b) {
  return detail::zip(a, b, detail::Sub{}, "operator-");
}
template <VectorLike V, Scalar S> auto operator*(V const& v, S s) {
  return detail::map(v, [s](auto const& x) { return detail::Mul{}(x, s); });
}
template <Scalar S, VectorLike V> auto operator*(S s, V const& v) {
  return detail::map(v, [s](auto const& x) { return detail::Mul{}(s, x); });
}
template <VectorLike V, Scalar S> auto operator/(V const& v, S s) {
  return detail::map(v, [s](auto const& x) { return detail::Div{}(x, s); });
}

// Compound assignment takes proxies by forwarding reference so `subvector(v,0,2) += w` works.
template <class A, VectorLike B>
  requires WritableVectorLike<std::remove_reference_t<A>> &&
           SizeCompatible<std::remove_cvref_t<A>, B>
std::remove_reference_t<A>& operator+=(A&& a, B const& b) {
  detail::zip_assign(a, b, [](auto const& x, auto const& y) { return x + y; }, "operator+=");
  return a;
}
template <class A, VectorLike B>
  requires WritableVectorLike<std::remove_reference_t<A>> &&
           SizeCompatible<std::remove_cvref_t<A>, B>
std::remove_reference_t<A>& operator-=(A&& a, B const& b) {
  detail::zip_assign(a, b, [](auto const& x, auto const& y) { return x - y; }, "operator-=");
  return a;
}
template <class A, Scalar S>
  requires WritableVectorLike<std::remove_reference_t<A>>
std::remove_reference_t<A>& operator*=(A&& a, S s) {
  for (std::size_t i = 0; i < a.size(); ++i) a(i) *= s;
  return a;
}
template <class A, Scalar S>
  requires WritableVectorLike<std::remove_reference_t<A>>
std::remove_reference_t<A>& operator/=(A&& a, S s) {
  for (std::size_t i = 0; i < a.size(); ++i) a(i) /= s;
  return a;
}

/// Same size and equal elements (vectors of different sizes are unequal).
template <VectorLike A, VectorLike B> bool operator==(A const& a, B const& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a(i) == b(i))) return false;
  return true;
}

/// Prints the size, then the elements: [3](1,2,3).
template <VectorLike V> std::ostream& operator<<(std::ostream& os, V const& v) {
  os << '[' << v.size() << "](";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) os << ',';
    if constexpr (sizeof(vector_value_t<V>) == 1 && std::is_integral_v<vector_value_t<V>>)
      os << int(v(i));  // print 8-bit integers as numbers, not characters
    else
      os << v(i);
  }
  return os << ')';
}

// ---- elem_* --------------------------------------------------------------------------------

template <VectorLike A, VectorLike B>
  requires SizeCompatible<A, B>
auto elem_sum(A const& a, B const& b) {
  return detail::zip(a, b, detail::Add{}, "elem_sum");
}
template <VectorLike V, Scalar S> auto elem_sum(V const& v, S s) {
  return detail::map(v, [s](auto const& x) { return detail::Add{}(x, s); });
}
template <Scalar S, VectorLike V> auto elem_sum(S s, V const& v) {
  return detail::map(v, [s](auto const& x) { return detail::Add{}(s, x); });
}
template <VectorLike A, VectorLike B>
  requires SizeCompatible<A, B>
auto elem_diff(A const& a, B const& b) {
  return detail::zip(a, b, detail::Sub{}, "elem_diff");
}
template <VectorLike V, Scalar S> auto elem_diff(V const& v, S s) {
  return detail::map(v, [s](auto const& x) { return detail::Sub{}(x, s); });
}
template <Scalar S, VectorLike V> auto elem_diff(S s, V const& v) {
  return detail::map(v, [s](auto const& x) { return detail::Sub{}(s, x); });
}
template <VectorLike A, VectorLike B>
  requires SizeCompatible<A, B>
auto elem_prod(A const& a, B const& b) {
  return detail::zip(a, b, detail::Mul{}, "elem_prod");
}
template <VectorLike V, Scalar S> auto elem_prod(V const& v, S s) { return v * s; }
template <Scalar S, VectorLike V> auto elem_prod(S s, V const& v) { return s * v; }
template <VectorLike A, VectorLike B>
  requires SizeCompatible<A, B>
auto elem_quot(A const& a, B const& b) {
  return detail::zip(a, b, detail::Div{}, "elem_quot");
}
template <VectorLike V, Scalar S> auto elem_quot(V const& v, S s) { return v / s; }
template <Scalar S, VectorLike V> auto elem_quot(S s, V const& v) {
  return detail::map(v, [s](auto const& x) { return detail::Div{}(s, x); });
}

// ---- Reductions ----------------------------------------------------------------------------

/// Sum of |v_i|.
template <VectorLike V> auto norm_1(V const& v) {
  decltype(detail::abs_value(v(0))) r = 0;
  for (std::size_t i = 0; i < v.size(); ++i) r += detail::abs_value(v(i));
  return r;
}
/// Sum of |v_i|^2.
template <VectorLike V> auto norm_2_sqr(V const& v) {
  using R = decltype(detail::abs_sqr(v(0)));
  // Sums start from the first term, not from 0: 0.0 + x is not foldable to x (signed
  // zeros), so starting from 0 would cost an extra add in every fixed-size reduction.
  constexpr std::size_t N = static_size_v<V>;
  const std::size_t n = N != 0 ? N : v.size();
  if (n == 0) return R(0);
  R r = detail::abs_sqr(v(0));
  for (std::size_t i = 1; i < n; ++i) r += detail::abs_sqr(v(i));
  return r;
}
/// Euclidean length (double for integer vectors).
template <VectorLike V> auto norm_2(V const& v) {
  using std::sqrt;
  return sqrt(norm_2_sqr(v));
}
/// max |v_i| (0 for an empty vector).
template <VectorLike V> auto norm_inf(V const& v) {
  decltype(detail::abs_value(v(0))) r = 0;
  for (std::size_t i = 0; i < v.size(); ++i) r = std::max(r, detail::abs_value(v(i)));
  return r;
}
/// Sum of the elements.
template <VectorLike V> auto sum(V const& v) {
  using T = vector_value_t<V>;
  SumType_t<T, T> r = 0;
  for (std::size_t i = 0; i < v.size(); ++i) r += v(i);
  return r;
}
/// Product of the elements (1 for an empty vector).
template <VectorLike V> auto prod(V const& v) {
  using T = vector_value_t<V>;
  ProductType_t<T, T> r = 1;
  for (std::size_t i = 0; i < v.size(); ++i) r *= v(i);
  return r;
}
/// v / |v|; a zero vector is returned unchanged rather than as NaNs.
template <VectorLike V> auto normalize(V const& v) {
  auto n = norm_2(v);
  using R = QuotientType_t<vector_value_t<V>, decltype(n)>;
  if (!(n > 0)) return Vector<R, static_size_v<V>>(v);
  return detail::map(v, [n](auto const& x) { return R(x / n); });
}
/// sum of a_i * b_i (no complex conjugation).
template <VectorLike A, VectorLike B>
  requires SizeCompatible<A, B>
auto dot_prod(A const& a, B const& b) {
  detail::check_sizes(a, b, "dot_prod");
  constexpr std::size_t N = detail::common_static_size<A, B>();
  using R = ProductType_t<vector_value_t<A>, vector_value_t<B>>;
  const std::size_t n = N != 0 ? N : a.size();
  if (n == 0) return R(0);
  R r = a(0) * b(0);  // from the first term: see norm_2_sqr
  for (std::size_t i = 1; i < n; ++i) r += a(i) * b(i);
  return r;
}
/// u x v, for 3-vectors only: a fixed size other than 3 does not compile, a dynamic one
/// other than 3 throws ArgumentErr.
template <VectorLike A, VectorLike B>
  requires((static_size_v<A> == 0 || static_size_v<A> == 3) &&
           (static_size_v<B> == 0 || static_size_v<B> == 3))
auto cross_prod(A const& a, B const& b) {
  if (a.size() != 3 || b.size() != 3)
    vw_throw(ArgumentErr() << "cross_prod: needs 3-vectors, given sizes " << a.size() << " and "
                           << b.size());
  using R = DifferenceType_t<ProductType_t<vector_value_t<A>, vector_value_t<B>>,
                             ProductType_t<vector_value_t<A>, vector_value_t<B>>>;
  return Vector<R, 3>(R(a(1) * b(2) - a(2) * b(1)), R(a(2) * b(0) - a(0) * b(2)),
                      R(a(0) * b(1) - a(1) * b(0)));
}

// ---- Sub-vectors ---------------------------------------------------------------------------

/// A writable view of n elements of v starting at `start` (const elements if v is const).
template <class V>
  requires StridedVector<std::remove_reference_t<V>>
auto subvector(V&& v, std::size_t start, std::size_t n) {
  if (start > v.size() || n > v.size() - start)
    vw_throw(ArgumentErr() << "subvector: elements [" << start << ", " << start + n
                           << ") of a vector of size " << v.size());
  using P = std::remove_reference_t<decltype(*v.data())>;
  return VectorProxy<P>(n, v.data() + std::ptrdiff_t(start) * v.stride(), v.stride());
}

} // namespace vw::math

// The public names are vw:: names too (operators are found by argument-dependent lookup).
namespace vw {
using math::Vector;
using math::Vector2;
using math::Vector3;
using math::Vector4;
using math::Vector2f;
using math::Vector3f;
using math::Vector4f;
using math::Vector2i;
using math::Vector3i;
using math::Vector4i;
using math::Vector2u;
using math::Vector3u;
using math::elem_sum;
using math::elem_diff;
using math::elem_prod;
using math::elem_quot;
using math::norm_1;
using math::norm_2;
using math::norm_2_sqr;
using math::norm_inf;
using math::sum;
using math::prod;
using math::normalize;
using math::dot_prod;
using math::cross_prod;
using math::subvector;
}

#endif // VW_MATH_VECTOR_H
