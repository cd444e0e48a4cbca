// VectorProxy: a non-owning vector view over memory the caller keeps alive, optionally
// strided (so a matrix column can be one). Assigning into a proxy writes through.
#ifndef VW_MATH_VECTOR_PROXY_H
#define VW_MATH_VECTOR_PROXY_H

#include <vw/Core/Exception.h>
#include <vw/Math/VectorConcepts.h>

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

namespace vw::math {

template <class T, std::size_t N> class Vector;

namespace detail {

/// True when writing `dst` element by element could clobber a not-yet-read element of
/// `src`: the two occupy overlapping address ranges.
template <class D, class S> bool overlaps(D const& dst, S const& src) {
  if constexpr (StridedVector<S const> &&
                std::is_same_v<vector_value_t<D>, vector_value_t<S>>) {
    if (dst.size() == 0 || src.size() == 0) return false;
    auto range = [](auto const& v) {
      auto a = reinterpret_cast<std::uintptr_t>(&v(0));
      auto b = reinterpret_cast<std::uintptr_t>(&v(v.size() - 1));
      return a < b ? std::pair{a, b} : std::pair{b, a};
    };
    auto [d0, d1] = range(dst);
    auto [s0, s1] = range(src);
    return d0 <= s1 && s0 <= d1;
  } else {
    return false;
  }
}

/// Copies `src` into the writable `dst` of the same size, via a temporary if they overlap.
template <class D, class S> void assign_elements(D& dst, S const& src) {
  if (dst.size() != src.size())
    vw_throw(ArgumentErr() << "Vector assignment: size " << src.size() << " into size "
                           << dst.size());
  if (overlaps(dst, src)) {
    Vector<vector_value_t<S>, static_size_v<S>> tmp(src);
    for (std::size_t i = 0; i < dst.size(); ++i) dst(i) = tmp(i);
  } else {
    for (std::size_t i = 0; i < dst.size(); ++i) dst(i) = src(i);
  }
}

} // namespace detail

/// A vector of N elements (N = 0: size given at run time) at data[i * stride]. Copying a
/// proxy copies the view; assigning to one copies elements into the viewed memory.
template <class T, std::size_t N = 0> class VectorProxy {
public:
  using value_type = std::remove_const_t<T>;
  using reference = T&;
  using const_reference = T&;  // constness is the viewed memory's, not the proxy's
  using iterator = StridedIterator<T>;
  using const_iterator = iterator;
  static constexpr std::size_t static_size = N;

  /// Fixed size: N elements at data, data + stride, ...
  explicit VectorProxy(T* data, std::ptrdiff_t stride = 1)
    requires(N != 0)
      : m_data(data), m_size(N), m_stride(stride) {}

  /// Dynamic size: `size` elements at data, data + stride, ...
  VectorProxy(std::size_t size, T* data, std::ptrdiff_t stride = 1)
    requires(N == 0)
      : m_data(data), m_size(size), m_stride(stride) {}

  VectorProxy(VectorProxy const&) = default;

  /// A proxy of mutable elements converts to one of const elements, and a fixed-size proxy
  /// to a dynamic one.
  template <class U, std::size_t M>
    requires((std::is_same_v<T, U> || std::is_same_v<T, U const>) && (N == M || N == 0))
  VectorProxy(VectorProxy<U, M> const& o) : m_data(o.data()), m_size(o.size()), m_stride(o.stride()) {}

  VectorProxy& operator=(VectorProxy const& v)
    requires(!std::is_const_v<T>)
  {
    detail::assign_elements(*this, v);
    return *this;
  }
  template <VectorLike V>
    requires(!std::is_const_v<T>)
  VectorProxy& operator=(V const& v) {
    detail::common_static_size<VectorProxy, V>();  // mismatched fixed sizes fail to compile
    detail::assign_elements(*this, v);
    return *this;
  }
  // operator= on a temporary (subvector(v,1,2) = ...) is the point of a proxy, so the
  // const overloads write through too.
  template <VectorLike V>
    requires(!std::is_const_v<T>)
  VectorProxy const& operator=(V const& v) const {
    detail::common_static_size<VectorProxy, V>();
    detail::assign_elements(const_cast<VectorProxy&>(*this), v);
    return *this;
  }

  constexpr std::size_t size() const {
    if constexpr (N != 0) return N;
    else return m_size;
  }
  /// A proxy cannot be resized; this only accepts its own size (for generic code).
  void set_size(std::size_t n, bool /*preserve*/ = false) const {
    if (n != size())
      vw_throw(ArgumentErr() << "Cannot resize a VectorProxy of size " << size() << " to " << n);
  }

  T& operator()(std::size_t i) const { return m_data[std::ptrdiff_t(i) * m_stride]; }
  T& operator[](std::size_t i) const { return m_data[std::ptrdiff_t(i) * m_stride]; }

  T& x() const requires(N >= 1) { return (*this)(0); }
  T& y() const requires(N >= 2) { return (*this)(1); }
  T& z() const requires(N >= 3) { return (*this)(2); }
  T& w() const requires(N >= 4) { return (*this)(3); }

  T* data() const { return m_data; }
  std::ptrdiff_t stride() const { return m_stride; }

  iterator begin() const { return iterator(m_data, m_stride); }
  iterator end() const { return iterator(m_data + std::ptrdiff_t(size()) * m_stride, m_stride); }

private:
  T* m_data;
  std::size_t m_size;
  std::ptrdiff_t m_stride;
};

} // namespace vw::math

namespace vw {
using math::VectorProxy;
using math::VectorLike;
using math::WritableVectorLike;
using math::StridedVector;
using math::StridedIterator;
}

#endif // VW_MATH_VECTOR_PROXY_H
