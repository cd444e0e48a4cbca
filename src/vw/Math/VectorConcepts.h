// The vector protocol shared by Vector, VectorProxy and subvector views: the VectorLike
// concept, the compile-time size trait, and the strided iterator the proxies use.
#ifndef VW_MATH_VECTOR_CONCEPTS_H
#define VW_MATH_VECTOR_CONCEPTS_H

#include <vw/FundamentalTypes.h>

#include <concepts>
#include <cstddef>
#include <iterator>
#include <type_traits>

namespace vw::math {

/// Anything with a value_type, size() and operator()(i): Vector, VectorProxy, user types.
template <class V>
concept VectorLike = !Scalar<V> && requires(V const& v, std::size_t i) {
  typename std::remove_cvref_t<V>::value_type;
  { v.size() } -> std::convertible_to<std::size_t>;
  v(i);
};

/// A VectorLike whose elements can be assigned through operator()(i).
template <class V>
concept WritableVectorLike = VectorLike<V> && requires(V& v, std::size_t i) {
  requires std::is_lvalue_reference_v<decltype(v(i))>;
  requires !std::is_const_v<std::remove_reference_t<decltype(v(i))>>;
};

/// A vector laid out in memory as data()[i * stride()]; subvector() needs this.
template <class V>
concept StridedVector = VectorLike<V> && requires(V& v) {
  { v.data() };
  { v.stride() } -> std::convertible_to<std::ptrdiff_t>;
};

namespace detail {
template <class V> constexpr std::size_t static_size_of() {
  if constexpr (requires { std::remove_cvref_t<V>::static_size; })
    return std::remove_cvref_t<V>::static_size;
  else
    return 0;
}
} // namespace detail

/// The size a vector type has at compile time, or 0 when it is only known at run time.
template <class V> inline constexpr std::size_t static_size_v = detail::static_size_of<V>();

template <VectorLike V> using vector_value_t = typename std::remove_cvref_t<V>::value_type;

namespace detail {

/// The static size of a result combining two operands: whichever is known. Two different
/// known sizes are a compile-time error.
template <class A, class B> constexpr std::size_t common_static_size() {
  constexpr std::size_t na = static_size_v<A>, nb = static_size_v<B>;
  static_assert(na == 0 || nb == 0 || na == nb, "vector sizes differ");
  return na != 0 ? na : nb;
}

/// Tag for the internal constructors that leave fixed-size storage uninitialized because
/// every element is about to be written (keeps arithmetic free of dead zeroing stores).
struct NoInit {};

} // namespace detail

/// Random-access iterator over elements spaced `stride` apart (a matrix column, say).
template <class T> class StridedIterator {
public:
  using iterator_category = std::random_access_iterator_tag;
  using value_type = std::remove_const_t<T>;
  using difference_type = std::ptrdiff_t;
  using pointer = T*;
  using reference = T&;

  StridedIterator() = default;
  StridedIterator(T* ptr, std::ptrdiff_t stride) : m_ptr(ptr), m_stride(stride) {}
  // A mutable iterator converts to a const one.
  template <class U>
    requires std::is_same_v<T, U const>
  StridedIterator(StridedIterator<U> const& o) : m_ptr(o.base()), m_stride(o.stride()) {}

  T& operator*() const { return *m_ptr; }
  T* operator->() const { return m_ptr; }
  T& operator[](difference_type n) const { return m_ptr[n * m_stride]; }
  StridedIterator& operator++() { m_ptr += m_stride; return *this; }
  StridedIterator operator++(int) { auto t = *this; ++*this; return t; }
  StridedIterator& operator--() { m_ptr -= m_stride; return *this; }
  StridedIterator operator--(int) { auto t = *this; --*this; return t; }
  StridedIterator& operator+=(difference_type n) { m_ptr += n * m_stride; return *this; }
  StridedIterator& operator-=(difference_type n) { m_ptr -= n * m_stride; return *this; }
  friend StridedIterator operator+(StridedIterator it, difference_type n) { return it += n; }
  friend StridedIterator operator+(difference_type n, StridedIterator it) { return it += n; }
  friend StridedIterator operator-(StridedIterator it, difference_type n) { return it -= n; }
  friend difference_type operator-(StridedIterator const& a, StridedIterator const& b) {
    return (a.m_ptr - b.m_ptr) / a.m_stride;
  }
  friend bool operator==(StridedIterator const& a, StridedIterator const& b) {
    return a.m_ptr == b.m_ptr;
  }
  friend auto operator<=>(StridedIterator const& a, StridedIterator const& b) {
    return a.m_stride >= 0 ? a.m_ptr <=> b.m_ptr : b.m_ptr <=> a.m_ptr;
  }

  T* base() const { return m_ptr; }
  std::ptrdiff_t stride() const { return m_stride; }

private:
  T* m_ptr = nullptr;
  std::ptrdiff_t m_stride = 1;
};

} // namespace vw::math

#endif // VW_MATH_VECTOR_CONCEPTS_H
