// The matrix protocol (MatrixLike and its static-size traits) and MatrixProxy, a
// non-owning row-major matrix view over memory with a row stride (so a block of a larger
// matrix can be one). Assigning into a proxy writes through.
#ifndef VW_MATH_MATRIX_PROXY_H
#define VW_MATH_MATRIX_PROXY_H

#include <vw/Core/Exception.h>
#include <vw/FundamentalTypes.h>

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <type_traits>

namespace vw::math {

/// Anything with a value_type, rows(), cols() and operator()(i, j).
template <class M>
concept MatrixLike = !Scalar<M> && requires(M const& m, std::size_t i) {
  typename std::remove_cvref_t<M>::value_type;
  { m.rows() } -> std::convertible_to<std::size_t>;
  { m.cols() } -> std::convertible_to<std::size_t>;
  m(i, i);
};

/// A MatrixLike laid out as data()[i * row_stride() + j]; submatrix() and select_* need it.
template <class M>
concept StridedMatrix = MatrixLike<M> && requires(M& m) {
  { m.data() };
  { m.row_stride() } -> std::convertible_to<std::ptrdiff_t>;
};

namespace detail {
template <class M> constexpr std::size_t static_rows_of() {
  if constexpr (requires { std::remove_cvref_t<M>::static_rows; })
    return std::remove_cvref_t<M>::static_rows;
  else
    return 0;
}
template <class M> constexpr std::size_t static_cols_of() {
  if constexpr (requires { std::remove_cvref_t<M>::static_cols; })
    return std::remove_cvref_t<M>::static_cols;
  else
    return 0;
}
} // namespace detail

/// Compile-time rows / cols of a matrix type, 0 when known only at run time.
template <class M> inline constexpr std::size_t static_rows_v = detail::static_rows_of<M>();
template <class M> inline constexpr std::size_t static_cols_v = detail::static_cols_of<M>();
template <MatrixLike M> using matrix_value_t = typename std::remove_cvref_t<M>::value_type;

template <class T, std::size_t R, std::size_t C> class Matrix;

/// Forward iterator over a strided matrix, across each row, then down to the next row.
template <class T> class MatrixIterator {
public:
  using iterator_category = std::forward_iterator_tag;
  using value_type = std::remove_const_t<T>;
  using difference_type = std::ptrdiff_t;
  using pointer = T*;
  using reference = T&;

  MatrixIterator() = default;
  MatrixIterator(T* row, std::size_t col, std::size_t cols, std::ptrdiff_t row_stride)
      : m_row(row), m_col(col), m_cols(cols), m_row_stride(row_stride) {}

  T& operator*() const { return m_row[m_col]; }
  T* operator->() const { return m_row + m_col; }
  MatrixIterator& operator++() {
    if (++m_col == m_cols) {
      m_col = 0;
      m_row += m_row_stride;
    }
    return *this;
  }
  MatrixIterator operator++(int) {
    auto t = *this;
    ++*this;
    return t;
  }
  friend bool operator==(MatrixIterator const& a, MatrixIterator const& b) {
    return a.m_row == b.m_row && a.m_col == b.m_col;
  }

private:
  T* m_row = nullptr;
  std::size_t m_col = 0, m_cols = 0;
  std::ptrdiff_t m_row_stride = 0;
};

namespace detail {

/// True when dst and src occupy overlapping memory (so element-wise copying could read
/// already-overwritten elements).
template <class D, class S> bool matrix_overlaps(D const& dst, S const& src) {
  if constexpr (StridedMatrix<S const> &&
                std::is_same_v<matrix_value_t<D>, matrix_value_t<S>>) {
    if (dst.rows() == 0 || dst.cols() == 0 || src.rows() == 0 || src.cols() == 0) return false;
    auto lo = [](auto const& m) { return reinterpret_cast<std::uintptr_t>(&m(0, 0)); };
    auto hi = [](auto const& m) {
      return reinterpret_cast<std::uintptr_t>(&m(m.rows() - 1, m.cols() - 1));
    };
    return lo(dst) <= hi(src) && lo(src) <= hi(dst);
  } else {
    return false;
  }
}

template <class D, class S> void assign_matrix(D& dst, S const& src) {
  if (dst.rows() != src.rows() || dst.cols() != src.cols())
    vw_throw(ArgumentErr() << "Matrix assignment: " << src.rows() << "x" << src.cols()
                           << " into " << dst.rows() << "x" << dst.cols());
  if (matrix_overlaps(dst, src)) {
    Matrix<matrix_value_t<S>, 0, 0> tmp(src);
    for (std::size_t i = 0; i < dst.rows(); ++i)
      for (std::size_t j = 0; j < dst.cols(); ++j) dst(i, j) = tmp(i, j);
  } else {
    for (std::size_t i = 0; i < dst.rows(); ++i)
      for (std::size_t j = 0; j < dst.cols(); ++j) dst(i, j) = src(i, j);
  }
}

} // namespace detail

/// A rows x cols view (R x C when fixed; R = C = 0 for run-time sizes) of row-major data with
/// element (i, j) at data[i * row_stride + j].
template <class T, std::size_t R = 0, std::size_t C = 0> class MatrixProxy {
  static_assert((R == 0) == (C == 0), "a MatrixProxy is either fully fixed or fully dynamic");

public:
  using value_type = std::remove_const_t<T>;
  using reference = T&;
  using const_reference = T&;  // constness is the viewed memory's
  using iterator = MatrixIterator<T>;
  using const_iterator = iterator;
  static constexpr std::size_t static_rows = R;
  static constexpr std::size_t static_cols = C;

  explicit MatrixProxy(T* data, std::ptrdiff_t row_stride = C)
    requires(R != 0)
      : m_data(data), m_rows(R), m_cols(C), m_row_stride(row_stride) {}

  /// row_stride 0 means packed rows (row_stride = cols).
  MatrixProxy(std::size_t rows, std::size_t cols, T* data, std::ptrdiff_t row_stride = 0)
    requires(R == 0)
      : m_data(data), m_rows(rows), m_cols(cols),
        m_row_stride(row_stride ? row_stride : std::ptrdiff_t(cols)) {}

  MatrixProxy(MatrixProxy const&) = default;

  template <class U, std::size_t R2, std::size_t C2>
    requires((std::is_same_v<T, U> || std::is_same_v<T, U const>) &&
             ((R == R2 && C == C2) || R == 0))
  MatrixProxy(MatrixProxy<U, R2, C2> const& o)
      : m_data(o.data()), m_rows(o.rows()), m_cols(o.cols()), m_row_stride(o.row_stride()) {}

  MatrixProxy& operator=(MatrixProxy const& m)
    requires(!std::is_const_v<T>)
  {
    detail::assign_matrix(*this, m);
    return *this;
  }
  template <MatrixLike M>
    requires(!std::is_const_v<T>)
  MatrixProxy& operator=(M const& m) {
    static_assert(R == 0 || static_rows_v<M> == 0 ||
                      (static_rows_v<M> == R && static_cols_v<M> == C),
                  "matrix sizes differ");
    detail::assign_matrix(*this, m);
    return *this;
  }

  constexpr std::size_t rows() const {
    if constexpr (R != 0) return R;
    else return m_rows;
  }
  constexpr std::size_t cols() const {
    if constexpr (C != 0) return C;
    else return m_cols;
  }
  /// A proxy cannot be resized; only its own size is accepted (for generic code).
  void set_size(std::size_t rows, std::size_t cols, bool /*preserve*/ = false) const {
    if (rows != this->rows() || cols != this->cols())
      vw_throw(ArgumentErr() << "Cannot resize a " << this->rows() << "x" << this->cols()
                             << " MatrixProxy to " << rows << "x" << cols);
  }

  T& operator()(std::size_t i, std::size_t j) const {
    return m_data[std::ptrdiff_t(i) * m_row_stride + std::ptrdiff_t(j)];
  }
  /// Row i as a pointer, so m[i][j] works.
  T* operator[](std::size_t i) const { return m_data + std::ptrdiff_t(i) * m_row_stride; }

  T* data() const { return m_data; }
  std::ptrdiff_t row_stride() const { return m_row_stride; }

  iterator begin() const { return iterator(m_data, 0, cols(), m_row_stride); }
  iterator end() const {
    // An empty matrix's end is its begin; otherwise one row past the last, column 0.
    if (rows() == 0 || cols() == 0) return begin();
    return iterator(m_data + std::ptrdiff_t(rows()) * m_row_stride, 0, cols(), m_row_stride);
  }

private:
  T* m_data;
  std::size_t m_rows, m_cols;
  std::ptrdiff_t m_row_stride;
};

} // namespace vw::math

namespace vw {
using math::MatrixLike;
using math::MatrixProxy;
} // namespace vw

#endif // VW_MATH_MATRIX_PROXY_H
