// Matrix<T,R,C>: a row-major matrix of fixed size R x C, or of run-time size when R = C = 0,
// with select_row / select_col / submatrix views and the functions of table 4.6 (arithmetic,
// products with matrices and vectors, elem_*, norms, trace, transpose, inverse, null).
// The functions take any MatrixLike (Matrix, MatrixProxy, submatrix); fixed-size arithmetic
// is plain loops over compile-time bounds, so it unrolls to straight-line code.
#ifndef VW_MATH_MATRIX_H
#define VW_MATH_MATRIX_H

#include <vw/Core/Exception.h>
#include <vw/FundamentalTypes.h>
#include <vw/Math/Lapack.h>
#include <vw/Math/MatrixProxy.h>
#include <vw/Math/Vector.h>
#include <vw/TypeDeduction.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <ostream>
#include <type_traits>
#include <vector>

namespace vw::math {

/// Two matrix types whose compile-time dimensions do not contradict each other.
template <class A, class B>
concept MatrixSizeCompatible =
    static_rows_v<A> == 0 || static_rows_v<B> == 0 ||
    (static_rows_v<A> == static_rows_v<B> && static_cols_v<A> == static_cols_v<B>);

/// A MatrixLike whose elements can be assigned through operator()(i, j).
template <class M>
concept WritableMatrixLike = MatrixLike<M> && requires(M& m, std::size_t i) {
  requires std::is_lvalue_reference_v<decltype(m(i, i))>;
  requires !std::is_const_v<std::remove_reference_t<decltype(m(i, i))>>;
};

// ---- Fixed size -------------------------------------------------------------------------

/// An R x C matrix stored in place, row-major; zero-initialized by default.
template <class T, std::size_t R = 0, std::size_t C = 0> class Matrix {
  static_assert(R != 0 && C != 0, "a Matrix is either fully fixed or fully dynamic");

public:
  using value_type = T;
  using reference = T&;
  using const_reference = T const&;
  using iterator = T*;
  using const_iterator = T const*;
  static constexpr std::size_t static_rows = R;
  static constexpr std::size_t static_cols = C;

  constexpr Matrix() : m_data{} {}
  /// Internal: storage left uninitialized for a result about to be filled in.
  explicit Matrix(detail::NoInit) {}

  /// All R*C elements, row by row: Matrix2x2(1, 2, 3, 4).
  template <class... A>
    requires(sizeof...(A) == R * C && R * C >= 2 && (std::is_convertible_v<A, T> && ...))
  constexpr Matrix(A... values) : m_data{static_cast<T>(values)...} {}

  /// Copies R*C elements of packed row-major data.
  explicit Matrix(T const* data) { std::copy(data, data + R * C, m_data); }

  template <MatrixLike M>
    requires MatrixSizeCompatible<Matrix, M>
  Matrix(M const& m) {
    check_size(m.rows(), m.cols());
    for (std::size_t i = 0; i < R; ++i)
      for (std::size_t j = 0; j < C; ++j) (*this)(i, j) = static_cast<T>(m(i, j));
  }

  Matrix(Matrix const&) = default;
  Matrix& operator=(Matrix const&) = default;

  template <MatrixLike M>
    requires MatrixSizeCompatible<Matrix, M>
  Matrix& operator=(M const& m) {
    detail::assign_matrix(*this, m);
    return *this;
  }

  static constexpr std::size_t rows() { return R; }
  static constexpr std::size_t cols() { return C; }
  /// A fixed-size matrix cannot change size; only R x C is accepted.
  void set_size(std::size_t rows, std::size_t cols, bool /*preserve*/ = false) {
    check_size(rows, cols);
  }
  void set_identity()
    requires(R == C)
  {
    for (std::size_t i = 0; i < R; ++i)
      for (std::size_t j = 0; j < C; ++j) (*this)(i, j) = T(i == j ? 1 : 0);
  }

  constexpr T& operator()(std::size_t i, std::size_t j) { return m_data[i * C + j]; }
  constexpr T const& operator()(std::size_t i, std::size_t j) const { return m_data[i * C + j]; }
  /// Row i as a pointer, so m[i][j] works.
  T* operator[](std::size_t i) { return m_data + i * C; }
  T const* operator[](std::size_t i) const { return m_data + i * C; }

  T* data() { return m_data; }
  T const* data() const { return m_data; }
  static constexpr std::ptrdiff_t row_stride() { return C; }

  iterator begin() { return m_data; }
  iterator end() { return m_data + R * C; }
  const_iterator begin() const { return m_data; }
  const_iterator end() const { return m_data + R * C; }

private:
  static void check_size(std::size_t rows, std::size_t cols) {
    if (rows != R || cols != C)
      vw_throw(ArgumentErr() << "Matrix of fixed size " << R << "x" << C << " given size "
                             << rows << "x" << cols);
  }
  T m_data[R * C];
};

// ---- Dynamic size -----------------------------------------------------------------------

/// A matrix whose size is chosen at run time, stored row-major on the heap.
template <class T> class Matrix<T, 0, 0> {
public:
  using value_type = T;
  using reference = T&;
  using const_reference = T const&;
  using iterator = T*;
  using const_iterator = T const*;
  static constexpr std::size_t static_rows = 0;
  static constexpr std::size_t static_cols = 0;

  Matrix() = default;
  /// rows x cols zeros.
  Matrix(std::size_t rows, std::size_t cols) : m_data(rows * cols), m_rows(rows), m_cols(cols) {}
  /// Copies rows*cols elements of packed row-major data.
  Matrix(std::size_t rows, std::size_t cols, T const* data)
      : m_data(data, data + rows * cols), m_rows(rows), m_cols(cols) {}

  template <MatrixLike M>
  Matrix(M const& m) : m_data(m.rows() * m.cols()), m_rows(m.rows()), m_cols(m.cols()) {
    for (std::size_t i = 0; i < m_rows; ++i)
      for (std::size_t j = 0; j < m_cols; ++j) (*this)(i, j) = static_cast<T>(m(i, j));
  }

  Matrix(Matrix const&) = default;
  Matrix(Matrix&&) noexcept = default;
  Matrix& operator=(Matrix const&) = default;
  Matrix& operator=(Matrix&&) noexcept = default;

  /// Takes the size of m. Copies first, so m may view this matrix's own memory.
  template <MatrixLike M> Matrix& operator=(M const& m) {
    Matrix tmp(m);
    swap(tmp);
    return *this;
  }

  std::size_t rows() const { return m_rows; }
  std::size_t cols() const { return m_cols; }
  /// Resizes; with preserve the overlapping entries are kept. Other entries are zero.
  void set_size(std::size_t rows, std::size_t cols, bool preserve = false) {
    std::vector<T> data(rows * cols);
    if (preserve)
      for (std::size_t i = 0; i < std::min(rows, m_rows); ++i)
        for (std::size_t j = 0; j < std::min(cols, m_cols); ++j)
          data[i * cols + j] = (*this)(i, j);
    m_data.swap(data);
    m_rows = rows;
    m_cols = cols;
  }
  /// Sets a square matrix to the identity; ArgumentErr if it is not square.
  void set_identity() {
    if (m_rows != m_cols)
      vw_throw(ArgumentErr() << "set_identity: matrix is " << m_rows << "x" << m_cols
                             << ", not square");
    for (std::size_t i = 0; i < m_rows; ++i)
      for (std::size_t j = 0; j < m_cols; ++j) (*this)(i, j) = T(i == j ? 1 : 0);
  }

  T& operator()(std::size_t i, std::size_t j) { return m_data[i * m_cols + j]; }
  T const& operator()(std::size_t i, std::size_t j) const { return m_data[i * m_cols + j]; }
  T* operator[](std::size_t i) { return m_data.data() + i * m_cols; }
  T const* operator[](std::size_t i) const { return m_data.data() + i * m_cols; }

  T* data() { return m_data.data(); }
  T const* data() const { return m_data.data(); }
  std::ptrdiff_t row_stride() const { return std::ptrdiff_t(m_cols); }

  iterator begin() { return m_data.data(); }
  iterator end() { return m_data.data() + m_data.size(); }
  const_iterator begin() const { return m_data.data(); }
  const_iterator end() const { return m_data.data() + m_data.size(); }

  void swap(Matrix& o) noexcept {
    m_data.swap(o.m_data);
    std::swap(m_rows, o.m_rows);
    std::swap(m_cols, o.m_cols);
  }

private:
  std::vector<T> m_data;
  std::size_t m_rows = 0, m_cols = 0;
};

using Matrix2x2 = Matrix<double, 2, 2>;
using Matrix3x3 = Matrix<double, 3, 3>;
using Matrix4x4 = Matrix<double, 4, 4>;
using Matrix2x2f = Matrix<float, 2, 2>;
using Matrix3x3f = Matrix<float, 3, 3>;
using Matrix4x4f = Matrix<float, 4, 4>;

// ---- Element-wise machinery -----------------------------------------------------------

namespace detail {

template <class R, std::size_t Rows, std::size_t Cols>
auto make_matrix(std::size_t rows, std::size_t cols) {
  if constexpr (Rows != 0 && Cols != 0) return Matrix<R, Rows, Cols>();  // see make_vector
  else return Matrix<R>(rows, cols);
}

template <class A, class B> void check_matrix_sizes(A const& a, B const& b, char const* what) {
  if constexpr (static_rows_v<A> == 0 || static_rows_v<B> == 0) {
    if (a.rows() != b.rows() || a.cols() != b.cols())
      vw_throw(ArgumentErr() << what << ": matrix sizes differ (" << a.rows() << "x" << a.cols()
                             << " and " << b.rows() << "x" << b.cols() << ")");
  }
}

template <class A, class B, class F> auto mzip(A const& a, B const& b, F f, char const* what) {
  check_matrix_sizes(a, b, what);
  constexpr std::size_t R = static_rows_v<A> ? static_rows_v<A> : static_rows_v<B>;
  constexpr std::size_t C = static_cols_v<A> ? static_cols_v<A> : static_cols_v<B>;
  using T = std::remove_cvref_t<decltype(f(a(0, 0), b(0, 0)))>;
  auto r = make_matrix<T, R, C>(a.rows(), a.cols());
  const std::size_t rows = R ? R : a.rows(), cols = C ? C : a.cols();
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j) r(i, j) = f(a(i, j), b(i, j));
  return r;
}

template <class A, class F> auto mmap(A const& a, F f) {
  constexpr std::size_t R = static_rows_v<A>, C = static_cols_v<A>;
  using T = std::remove_cvref_t<decltype(f(a(0, 0)))>;
  auto r = make_matrix<T, R, C>(a.rows(), a.cols());
  const std::size_t rows = R ? R : a.rows(), cols = C ? C : a.cols();
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j) r(i, j) = f(a(i, j));
  return r;
}

template <class A, class B, class F>
void mzip_assign(A& a, B const& b, F f, char const* what) {
  check_matrix_sizes(a, b, what);
  if (matrix_overlaps(a, b)) {
    Matrix<matrix_value_t<B>> tmp(b);
    for (std::size_t i = 0; i < a.rows(); ++i)
      for (std::size_t j = 0; j < a.cols(); ++j) a(i, j) = f(a(i, j), tmp(i, j));
  } else {
    for (std::size_t i = 0; i < a.rows(); ++i)
      for (std::size_t j = 0; j < a.cols(); ++j) a(i, j) = f(a(i, j), b(i, j));
  }
}

template <class M> void check_square(M const& m, char const* what) {
  if (m.rows() != m.cols())
    vw_throw(ArgumentErr() << what << ": matrix is " << m.rows() << "x" << m.cols()
                           << ", not square");
}

} // namespace detail

// ---- Operators ---------------------------------------------------------------------------

template <MatrixLike M> auto operator-(M const& m) {
  return detail::mmap(m, [](auto const& x) { return -x; });
}
template <MatrixLike A, MatrixLike B>
  requires MatrixSizeCompatible<A, B>
auto operator+(A const& a, B const& b) {
  return detail::mzip(a, b, detail::Add{}, "operator+");
}
template <MatrixLike A, MatrixLike B>
  requires MatrixSizeCompatible<A, B>
auto operator-(A const& a, B const& b) {
  return detail::mzip(a, b, detail::Sub{}, "operator-");
}
template <MatrixLike M, Scalar S> auto operator*(M const& m, S s) {
  return detail::mmap(m, [s](auto const& x) { return detail::Mul{}(x, s); });
}
template <Scalar S, MatrixLike M> auto operator*(S s, M const& m) {
  return detail::mmap(m, [s](auto const& x) { return detail::Mul{}(s, x); });
}
template <MatrixLike M, Scalar S> auto operator/(M const& m, S s) {
  return detail::mmap(m, [s](auto const& x) { return detail::Div{}(x, s); });
}

template <class A, MatrixLike B>
  requires WritableMatrixLike<std::remove_reference_t<A>> &&
           MatrixSizeCompatible<std::remove_cvref_t<A>, B>
std::remove_reference_t<A>& operator+=(A&& a, B const& b) {
  detail::mzip_assign(a, b, [](auto const& x, auto const& y) { return x + y; }, "operator+=");
  return a;
}
template <class A, MatrixLike B>
  requires WritableMatrixLike<std::remove_reference_t<A>> &&
           MatrixSizeCompatible<std::remove_cvref_t<A>, B>
std::remove_reference_t<A>& operator-=(A&& a, B const& b) {
  detail::mzip_assign(a, b, [](auto const& x, auto const& y) { return x - y; }, "operator-=");
  return a;
}
template <class A, Scalar S>
  requires WritableMatrixLike<std::remove_reference_t<A>>
std::remove_reference_t<A>& operator*=(A&& a, S s) {
  for (std::size_t i = 0; i < a.rows(); ++i)
    for (std::size_t j = 0; j < a.cols(); ++j) a(i, j) *= s;
  return a;
}
template <class A, Scalar S>
  requires WritableMatrixLike<std::remove_reference_t<A>>
std::remove_reference_t<A>& operator/=(A&& a, S s) {
  for (std::size_t i = 0; i < a.rows(); ++i)
    for (std::size_t j = 0; j < a.cols(); ++j) a(i, j) /= s;
  return a;
}

/// Matrix product. Fixed when a's rows and b's columns are known at compile time; a known
/// inner dimension mismatch does not compile, a run-time one throws ArgumentErr.
template <MatrixLike A, MatrixLike B>
  requires(static_cols_v<A> == 0 || static_rows_v<B> == 0 || static_cols_v<A> == static_rows_v<B>)
auto operator*(A const& a, B const& b) {
  if constexpr (static_cols_v<A> == 0 || static_rows_v<B> == 0) {
    if (a.cols() != b.rows())
      vw_throw(ArgumentErr() << "Matrix product: " << a.rows() << "x" << a.cols() << " times "
                             << b.rows() << "x" << b.cols());
  }
  constexpr std::size_t R = static_rows_v<A>, C = static_cols_v<B>;
  constexpr std::size_t K = static_cols_v<A> ? static_cols_v<A> : static_rows_v<B>;
  using T = ProductType_t<matrix_value_t<A>, matrix_value_t<B>>;
  using Sum = SumType_t<T, T>;
  auto r = detail::make_matrix<Sum, R, C>(a.rows(), b.cols());
  const std::size_t rows = R ? R : a.rows(), cols = C ? C : b.cols(), inner = K ? K : a.cols();
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j) {
      // From the first term (see norm_2_sqr); an empty inner dimension gives 0.
      Sum acc = inner ? Sum(a(i, 0) * b(0, j)) : Sum(0);
      for (std::size_t k = 1; k < inner; ++k) acc += a(i, k) * b(k, j);
      r(i, j) = acc;
    }
  return r;
}

/// Matrix-vector product m v.
template <MatrixLike M, VectorLike V>
  requires(static_cols_v<M> == 0 || static_size_v<V> == 0 || static_cols_v<M> == static_size_v<V>)
auto operator*(M const& m, V const& v) {
  if constexpr (static_cols_v<M> == 0 || static_size_v<V> == 0) {
    if (m.cols() != v.size())
      vw_throw(ArgumentErr() << "Matrix-vector product: " << m.rows() << "x" << m.cols()
                             << " times a vector of size " << v.size());
  }
  constexpr std::size_t R = static_rows_v<M>;
  constexpr std::size_t K = static_cols_v<M> ? static_cols_v<M> : static_size_v<V>;
  using T = ProductType_t<matrix_value_t<M>, vector_value_t<V>>;
  using Sum = SumType_t<T, T>;
  auto r = detail::make_vector<Sum, R>(m.rows());
  const std::size_t rows = R ? R : m.rows(), inner = K ? K : m.cols();
  for (std::size_t i = 0; i < rows; ++i) {
    Sum acc = inner ? Sum(m(i, 0) * v(0)) : Sum(0);
    for (std::size_t k = 1; k < inner; ++k) acc += m(i, k) * v(k);
    r(i) = acc;
  }
  return r;
}

/// Row-vector product v^T m.
template <VectorLike V, MatrixLike M>
  requires(static_rows_v<M> == 0 || static_size_v<V> == 0 || static_rows_v<M> == static_size_v<V>)
auto operator*(V const& v, M const& m) {
  if constexpr (static_rows_v<M> == 0 || static_size_v<V> == 0) {
    if (m.rows() != v.size())
      vw_throw(ArgumentErr() << "Vector-matrix product: a vector of size " << v.size()
                             << " times " << m.rows() << "x" << m.cols());
  }
  constexpr std::size_t C = static_cols_v<M>;
  constexpr std::size_t K = static_rows_v<M> ? static_rows_v<M> : static_size_v<V>;
  using T = ProductType_t<vector_value_t<V>, matrix_value_t<M>>;
  using Sum = SumType_t<T, T>;
  auto r = detail::make_vector<Sum, C>(m.cols());
  const std::size_t cols = C ? C : m.cols(), inner = K ? K : m.rows();
  for (std::size_t j = 0; j < cols; ++j) {
    Sum acc = inner ? Sum(v(0) * m(0, j)) : Sum(0);
    for (std::size_t k = 1; k < inner; ++k) acc += v(k) * m(k, j);
    r(j) = acc;
  }
  return r;
}

/// a = a * b for a square b.
template <class A, MatrixLike B>
  requires WritableMatrixLike<std::remove_reference_t<A>>
std::remove_reference_t<A>& operator*=(A&& a, B const& b) {
  a = a * b;
  return a;
}

/// Same size and equal elements.
template <MatrixLike A, MatrixLike B> bool operator==(A const& a, B const& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (std::size_t i = 0; i < a.rows(); ++i)
    for (std::size_t j = 0; j < a.cols(); ++j)
      if (!(a(i, j) == b(i, j))) return false;
  return true;
}

/// Prints rows,cols then the rows: [2,2]((1,2)(3,4)).
template <MatrixLike M> std::ostream& operator<<(std::ostream& os, M const& m) {
  os << '[' << m.rows() << ',' << m.cols() << "](";
  for (std::size_t i = 0; i < m.rows(); ++i) {
    os << '(';
    for (std::size_t j = 0; j < m.cols(); ++j) {
      if (j) os << ',';
      if constexpr (sizeof(matrix_value_t<M>) == 1 && std::is_integral_v<matrix_value_t<M>>)
        os << int(m(i, j));
      else
        os << m(i, j);
    }
    os << ')';
  }
  return os << ')';
}

// ---- elem_* --------------------------------------------------------------------------------

template <MatrixLike A, MatrixLike B>
  requires MatrixSizeCompatible<A, B>
auto elem_sum(A const& a, B const& b) {
  return detail::mzip(a, b, detail::Add{}, "elem_sum");
}
template <MatrixLike M, Scalar S> auto elem_sum(M const& m, S s) {
  return detail::mmap(m, [s](auto const& x) { return detail::Add{}(x, s); });
}
template <Scalar S, MatrixLike M> auto elem_sum(S s, M const& m) {
  return detail::mmap(m, [s](auto const& x) { return detail::Add{}(s, x); });
}
template <MatrixLike A, MatrixLike B>
  requires MatrixSizeCompatible<A, B>
auto elem_diff(A const& a, B const& b) {
  return detail::mzip(a, b, detail::Sub{}, "elem_diff");
}
template <MatrixLike M, Scalar S> auto elem_diff(M const& m, S s) {
  return detail::mmap(m, [s](auto const& x) { return detail::Sub{}(x, s); });
}
template <Scalar S, MatrixLike M> auto elem_diff(S s, M const& m) {
  return detail::mmap(m, [s](auto const& x) { return detail::Sub{}(s, x); });
}
template <MatrixLike A, MatrixLike B>
  requires MatrixSizeCompatible<A, B>
auto elem_prod(A const& a, B const& b) {
  return detail::mzip(a, b, detail::Mul{}, "elem_prod");
}
template <MatrixLike M, Scalar S> auto elem_prod(M const& m, S s) { return m * s; }
template <Scalar S, MatrixLike M> auto elem_prod(S s, M const& m) { return s * m; }
template <MatrixLike A, MatrixLike B>
  requires MatrixSizeCompatible<A, B>
auto elem_quot(A const& a, B const& b) {
  return detail::mzip(a, b, detail::Div{}, "elem_quot");
}
template <MatrixLike M, Scalar S> auto elem_quot(M const& m, S s) { return m / s; }
template <Scalar S, MatrixLike M> auto elem_quot(S s, M const& m) {
  return detail::mmap(m, [s](auto const& x) { return detail::Div{}(s, x); });
}

// ---- Reductions and norms ------------------------------------------------------------------

/// Maximum over columns of the sum of |m_ij| down the column.
template <MatrixLike M> auto norm_1(M const& m) {
  using A = decltype(detail::abs_value(m(0, 0)));
  A best = 0;
  for (std::size_t j = 0; j < m.cols(); ++j) {
    A s = 0;
    for (std::size_t i = 0; i < m.rows(); ++i) s += detail::abs_value(m(i, j));
    best = std::max(best, s);
  }
  return best;
}
/// Maximum over rows of the sum of |m_ij| along the row.
template <MatrixLike M> auto norm_inf(M const& m) {
  using A = decltype(detail::abs_value(m(0, 0)));
  A best = 0;
  for (std::size_t i = 0; i < m.rows(); ++i) {
    A s = 0;
    for (std::size_t j = 0; j < m.cols(); ++j) s += detail::abs_value(m(i, j));
    best = std::max(best, s);
  }
  return best;
}
/// sqrt of the sum of |m_ij|^2.
template <MatrixLike M> auto norm_frobenius(M const& m) {
  decltype(detail::abs_sqr(m(0, 0))) s = 0;
  for (std::size_t i = 0; i < m.rows(); ++i)
    for (std::size_t j = 0; j < m.cols(); ++j) s += detail::abs_sqr(m(i, j));
  using std::sqrt;
  return sqrt(s);
}
/// The largest singular value (by LAPACK's SVD), in float for float matrices, else double.
template <MatrixLike M> auto norm_2(M const& m) {
  using F = lapack::real_t<matrix_value_t<M>>;
  const std::size_t rows = m.rows(), cols = m.cols();
  if (rows == 0 || cols == 0) return F(0);
  auto a = lapack::to_column_major<F>(m);
  std::vector<F> s(std::min(rows, cols));
  if (lapack::gesdd('N', int(rows), int(cols), a.data(), int(rows), s.data(), nullptr, 1,
                    nullptr, 1) > 0)
    vw_throw(MathErr() << "norm_2: SVD did not converge");
  return s[0];
}
template <MatrixLike M> auto sum(M const& m) {
  using T = matrix_value_t<M>;
  SumType_t<T, T> r = 0;
  for (std::size_t i = 0; i < m.rows(); ++i)
    for (std::size_t j = 0; j < m.cols(); ++j) r += m(i, j);
  return r;
}
template <MatrixLike M> auto prod(M const& m) {
  using T = matrix_value_t<M>;
  ProductType_t<T, T> r = 1;
  for (std::size_t i = 0; i < m.rows(); ++i)
    for (std::size_t j = 0; j < m.cols(); ++j) r *= m(i, j);
  return r;
}
/// Sum of the diagonal of a square matrix.
template <MatrixLike M>
  requires(static_rows_v<M> == static_cols_v<M>)
auto trace(M const& m) {
  detail::check_square(m, "trace");
  using T = matrix_value_t<M>;
  SumType_t<T, T> r = 0;
  for (std::size_t i = 0; i < m.rows(); ++i) r += m(i, i);
  return r;
}
template <MatrixLike M> auto transpose(M const& m) {
  constexpr std::size_t R = static_rows_v<M>, C = static_cols_v<M>;
  auto r = detail::make_matrix<matrix_value_t<M>, C, R>(m.cols(), m.rows());
  for (std::size_t i = 0; i < m.rows(); ++i)
    for (std::size_t j = 0; j < m.cols(); ++j) r(j, i) = m(i, j);
  return r;
}

/// The inverse of a square matrix, in float for float matrices, else double. MathErr when
/// it is singular. Fixed 2x2 and 3x3 use the closed form (adjugate / determinant); other
/// sizes LU-factor with LAPACK.
template <MatrixLike M>
  requires(static_rows_v<M> == static_cols_v<M>)
auto inverse(M const& m) {
  detail::check_square(m, "inverse");
  using F = lapack::real_t<matrix_value_t<M>>;
  constexpr std::size_t N = static_rows_v<M>;
  if constexpr (N == 1) {
    if (m(0, 0) == 0) vw_throw(MathErr() << "inverse: matrix is singular");
    const F v = F(1) / F(m(0, 0));
    return Matrix<F, 1, 1>(&v);
  } else if constexpr (N == 2) {
    const F a = F(m(0, 0)), b = F(m(0, 1)), c = F(m(1, 0)), d = F(m(1, 1));
    const F det = a * d - b * c;
    if (det == 0) vw_throw(MathErr() << "inverse: matrix is singular");
    return Matrix<F, 2, 2>(d / det, -b / det, -c / det, a / det);
  } else if constexpr (N == 3) {
    Matrix<F, 3, 3> a(m), r(detail::NoInit{});
    // Cofactors, transposed into place: r = adj(a).
    r(0, 0) = a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1);
    r(0, 1) = a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2);
    r(0, 2) = a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1);
    r(1, 0) = a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2);
    r(1, 1) = a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0);
    r(1, 2) = a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2);
    r(2, 0) = a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0);
    r(2, 1) = a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1);
    r(2, 2) = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
    const F det = a(0, 0) * r(0, 0) + a(0, 1) * r(1, 0) + a(0, 2) * r(2, 0);
    if (det == 0) vw_throw(MathErr() << "inverse: matrix is singular");
    r /= det;
    return r;
  } else {
    const std::size_t n = m.rows();
    auto a = lapack::to_column_major<F>(m);
    std::vector<int> ipiv(n);
    if (lapack::getrf(int(n), int(n), a.data(), int(n), ipiv.data()) > 0 ||
        lapack::getri(int(n), a.data(), int(n), ipiv.data()) > 0)
      vw_throw(MathErr() << "inverse: matrix is singular");
    auto r = detail::make_matrix<F, N, N>(n, n);
    lapack::from_column_major(a.data(), n, n, n, r);
    return r;
  }
}

/// A basis of the null space of m: a cols x k matrix whose orthonormal columns span
/// { x : m x = 0 }, from the SVD. Singular values <= tol count as zero; tol < 0 means
/// max(rows, cols) * largest singular value * machine epsilon.
template <MatrixLike M> auto null(M const& m, double tol = -1) {
  using F = lapack::real_t<matrix_value_t<M>>;
  const std::size_t rows = m.rows(), cols = m.cols();
  if (cols == 0) return Matrix<F>(0, 0);
  if (rows == 0) {  // everything is in the null space
    Matrix<F> id(cols, cols);
    id.set_identity();
    return id;
  }
  auto a = lapack::to_column_major<F>(m);
  std::vector<F> s(std::min(rows, cols)), u(rows * rows), vt(cols * cols);
  if (lapack::gesdd('A', int(rows), int(cols), a.data(), int(rows), s.data(), u.data(),
                    int(rows), vt.data(), int(cols)) > 0)
    vw_throw(MathErr() << "null: SVD did not converge");
  if (tol < 0)
    tol = double(std::max(rows, cols)) * double(s[0]) * std::numeric_limits<F>::epsilon();
  std::size_t rank = 0;
  while (rank < s.size() && double(s[rank]) > tol) ++rank;
  // Rows rank.. of VT (column-major, leading dimension cols) are the basis vectors.
  Matrix<F> basis(cols, cols - rank);
  for (std::size_t k = rank; k < cols; ++k)
    for (std::size_t i = 0; i < cols; ++i) basis(i, k - rank) = vt[i * cols + k];
  return basis;
}

// ---- Views ---------------------------------------------------------------------------------

namespace detail {
template <class M> using element_of = std::remove_reference_t<decltype(*std::declval<M&>().data())>;
}

/// Row i of m as a writable vector view (const elements for a const matrix).
template <class M>
  requires StridedMatrix<std::remove_reference_t<M>>
auto select_row(M&& m, std::size_t i) {
  if (i >= m.rows())
    vw_throw(ArgumentErr() << "select_row: row " << i << " of a matrix with " << m.rows()
                           << " rows");
  using P = detail::element_of<M>;
  constexpr std::size_t C = static_cols_v<M>;
  auto* row = m.data() + std::ptrdiff_t(i) * m.row_stride();
  if constexpr (C != 0) return VectorProxy<P, C>(row, 1);
  else return VectorProxy<P>(m.cols(), row, 1);
}

/// Column j of m as a writable vector view, strided by the row stride.
template <class M>
  requires StridedMatrix<std::remove_reference_t<M>>
auto select_col(M&& m, std::size_t j) {
  if (j >= m.cols())
    vw_throw(ArgumentErr() << "select_col: column " << j << " of a matrix with " << m.cols()
                           << " columns");
  using P = detail::element_of<M>;
  constexpr std::size_t R = static_rows_v<M>;
  auto* col = m.data() + std::ptrdiff_t(j);
  if constexpr (R != 0) return VectorProxy<P, R>(col, m.row_stride());
  else return VectorProxy<P>(m.rows(), col, m.row_stride());
}

/// The rows x cols block of m whose top-left element is (row, col), as a writable view.
template <class M>
  requires StridedMatrix<std::remove_reference_t<M>>
auto submatrix(M&& m, std::size_t row, std::size_t col, std::size_t rows, std::size_t cols) {
  if (row > m.rows() || rows > m.rows() - row || col > m.cols() || cols > m.cols() - col)
    vw_throw(ArgumentErr() << "submatrix: " << rows << "x" << cols << " block at (" << row
                           << "," << col << ") of a " << m.rows() << "x" << m.cols()
                           << " matrix");
  using P = detail::element_of<M>;
  return MatrixProxy<P>(rows, cols,
                        m.data() + std::ptrdiff_t(row) * m.row_stride() + std::ptrdiff_t(col),
                        m.row_stride());
}

} // namespace vw::math

namespace vw {
using math::Matrix;
using math::WritableMatrixLike;
using math::Matrix2x2;
using math::Matrix3x3;
using math::Matrix4x4;
using math::Matrix2x2f;
using math::Matrix3x3f;
using math::Matrix4x4f;
using math::norm_frobenius;
using math::trace;
using math::transpose;
using math::inverse;
using math::null;
using math::select_row;
using math::select_col;
using math::submatrix;
using math::elem_sum;
using math::elem_diff;
using math::elem_prod;
using math::elem_quot;
using math::norm_1;
using math::norm_2;
using math::norm_inf;
using math::sum;
using math::prod;
} // namespace vw

#endif // VW_MATH_MATRIX_H
