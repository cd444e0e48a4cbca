// The view protocol (chapter 14.1): what every image view provides, the CRTP base
// ImageViewBase<Impl> of the documented API, and the C++20 concepts that check it.
//
// A view V has
//   pixel_type, result_type                 what it holds, what operator() returns
//   cols() rows() planes()                  its size
//   operator()(x, y, p = 0)                 one pixel
//   row(y, p)                               an object r with r[x] == (*this)(x, y, p):
//                                           the rasterizer's inner loops go through it, so a
//                                           view over memory returns a raw pointer row and a
//                                           per-pixel view combines its children's rows
//   prerasterize(bbox)                      something cheap to read over bbox, in the same
//                                           coordinates (a filter materializes its input there)
//   rasterize(dest, bbox)                   writes the bbox region of itself into dest
// ImageViewBase supplies row() (through operator()), origin(), channels(), begin()/end() (PixelIterator)
// and rasterize() for views that have nothing better.
#ifndef VW_IMAGE_IMAGEVIEWBASE_H
#define VW_IMAGE_IMAGEVIEWBASE_H

#include <vw/FundamentalTypes.h>
#include <vw/Image/Aliasing.h>
#include <vw/Image/PixelTypeInfo.h>
#include <vw/Image/ViewTraits.h>
#include <vw/Math/BBox.h>

#include <compare>
#include <concepts>
#include <cstddef>
#include <iterator>
#include <utility>
#include <type_traits>

namespace vw {

template <class ImplT> struct ImageViewBase;

/// Anything with the view protocol above, deriving from ImageViewBase.
template <class V>
concept ImageViewConcept =
    std::derived_from<std::remove_cvref_t<V>, ImageViewBase<std::remove_cvref_t<V>>> &&
    requires(std::remove_cvref_t<V> const& v, int32 i) {
      typename std::remove_cvref_t<V>::pixel_type;
      typename std::remove_cvref_t<V>::result_type;
      { v.cols() } -> std::convertible_to<int32>;
      { v.rows() } -> std::convertible_to<int32>;
      { v.planes() } -> std::convertible_to<int32>;
      v(i, i);
      v(i, i, i);
      v.row(i, i)[i];
      v.prerasterize(BBox2i());
    };

/// A view whose pixels can be assigned: its result_type is a reference (an ImageView, a crop
/// or a channel of one).
template <class V>
concept WritableView =
    ImageViewConcept<V> && std::is_lvalue_reference_v<typename std::remove_cvref_t<V>::result_type> &&
    !std::is_const_v<std::remove_reference_t<typename std::remove_cvref_t<V>::result_type>>;

/// A view that assignment may resize (ImageView).
template <class V>
concept ResizableView = WritableView<V> && requires(std::remove_cvref_t<V>& v, int32 n) {
  v.set_size(n, n, n);
};

/// The pixel type of a view.
template <class V> using view_pixel_t = typename std::remove_cvref_t<V>::pixel_type;

/// The bounding box of a whole view: (0, 0) to (cols, rows).
template <class V> BBox2i bounding_box(ImageViewBase<V> const& view);

/// Row accessor of a view that has nothing faster: calls operator() per pixel.
template <class ViewT> class ProceduralRow {
public:
  ProceduralRow(ViewT const& view, int32 y, int32 p) : m_view(&view), m_y(y), m_p(p) {}
  decltype(auto) operator[](int32 x) const { return (*m_view)(x, m_y, m_p); }

private:
  ViewT const* m_view;
  int32 m_y, m_p;
};

/// The classic pixel accessor of table 14.1 (origin()): a movable cursor over a view.
template <class ViewT> class ProceduralPixelAccessor {
public:
  using result_type = typename ViewT::result_type;
  ProceduralPixelAccessor(ViewT const& view, int32 x = 0, int32 y = 0, int32 p = 0)
      : m_view(&view), m_x(x), m_y(y), m_p(p) {}
  ProceduralPixelAccessor& next_col() { ++m_x; return *this; }
  ProceduralPixelAccessor& prev_col() { --m_x; return *this; }
  ProceduralPixelAccessor& next_row() { ++m_y; return *this; }
  ProceduralPixelAccessor& prev_row() { --m_y; return *this; }
  ProceduralPixelAccessor& next_plane() { ++m_p; return *this; }
  ProceduralPixelAccessor& prev_plane() { --m_p; return *this; }
  ProceduralPixelAccessor& advance(int32 dx, int32 dy, int32 dp = 0) {
    m_x += dx; m_y += dy; m_p += dp;
    return *this;
  }
  result_type operator*() const { return (*m_view)(m_x, m_y, m_p); }

private:
  ViewT const* m_view;
  int32 m_x, m_y, m_p;
};

template <class V, class DestT> void rasterize(V const& src, DestT const& dest, BBox2i const& bbox);

/// Table 14.1's STL iterator, for every view: it visits pixel (x, y, p) in ImageView's
/// memory order (x fastest, then y, then the plane) and *it is view(x, y, p), a reference
/// for writable views (std::fill on a crop writes the image) and a value for lazy ones.
/// Random access; iterators compare by position, and hold a pointer to the view, which must
/// outlive them (as a container must outlive its iterators).
template <class ViewT> class PixelIterator {
public:
  using reference = decltype(std::declval<ViewT const&>()(0, 0, 0));
  using value_type = std::remove_cvref_t<reference>;
  using difference_type = std::ptrdiff_t;
  using pointer = void;
  // A value-returning (lazy) view gives an input iterator in C++17 terms (its reference is
  // not a reference) that supports every random-access operation.
  using iterator_category = std::conditional_t<std::is_lvalue_reference_v<reference>,
                                               std::random_access_iterator_tag, std::input_iterator_tag>;
  using iterator_concept = std::random_access_iterator_tag;

  PixelIterator() = default;
  PixelIterator(ViewT const& view, difference_type index)
      : m_view(&view), m_cols(view.cols()), m_rows(view.rows()) { seek(index); }

  reference operator*() const { return (*m_view)(m_x, m_y, m_p); }
  reference operator[](difference_type n) const { return *(*this + n); }
  /// The position of the pixel this iterator is at.
  int32 x() const { return m_x; }
  int32 y() const { return m_y; }
  int32 p() const { return m_p; }

  PixelIterator& operator++() {
    ++m_index;
    if (++m_x == m_cols) {
      m_x = 0;
      if (++m_y == m_rows) { m_y = 0; ++m_p; }
    }
    return *this;
  }
  PixelIterator operator++(int) { PixelIterator t = *this; ++*this; return t; }
  PixelIterator& operator--() { seek(m_index - 1); return *this; }
  PixelIterator operator--(int) { PixelIterator t = *this; --*this; return t; }
  PixelIterator& operator+=(difference_type n) { seek(m_index + n); return *this; }
  PixelIterator& operator-=(difference_type n) { seek(m_index - n); return *this; }
  friend PixelIterator operator+(PixelIterator it, difference_type n) { return it += n; }
  friend PixelIterator operator+(difference_type n, PixelIterator it) { return it += n; }
  friend PixelIterator operator-(PixelIterator it, difference_type n) { return it -= n; }
  friend difference_type operator-(PixelIterator const& a, PixelIterator const& b) { return a.m_index - b.m_index; }
  friend bool operator==(PixelIterator const& a, PixelIterator const& b) { return a.m_index == b.m_index; }
  friend auto operator<=>(PixelIterator const& a, PixelIterator const& b) { return a.m_index <=> b.m_index; }

private:
  void seek(difference_type index) {
    m_index = index;
    difference_type const plane = difference_type(m_cols) * m_rows;
    if (plane <= 0) { m_x = m_y = 0; m_p = 0; return; }
    m_p = int32(index / plane);
    difference_type const in_plane = index - difference_type(m_p) * plane;
    m_y = int32(in_plane / m_cols);
    m_x = int32(in_plane - difference_type(m_y) * m_cols);
  }
  ViewT const* m_view = nullptr;
  difference_type m_index = 0;
  int32 m_cols = 0, m_rows = 0, m_x = 0, m_y = 0, m_p = 0;
};

/// CRTP base of every view. impl() reaches the concrete view.
template <class ImplT> struct ImageViewBase {
  ImplT& impl() { return static_cast<ImplT&>(*this); }
  ImplT const& impl() const { return static_cast<ImplT const&>(*this); }

  /// Per-pixel row access; views over memory or with a fused expression override it.
  ProceduralRow<ImplT> row(int32 y, int32 p = 0) const { return {impl(), y, p}; }
  ProceduralPixelAccessor<ImplT> origin() const { return {impl()}; }
  /// Channels per pixel (PixelNumChannels of pixel_type: a PixelMask counts its validity).
  int32 channels() const { return int32(PixelNumChannels_v<typename ImplT::pixel_type>); }

  /// STL iteration over every pixel (PixelIterator); ImageView has raw pointers instead.
  using iterator = PixelIterator<ImplT>;
  using const_iterator = iterator;
  iterator begin() const { return iterator(impl(), 0); }
  iterator end() const {
    return iterator(impl(), std::ptrdiff_t(impl().cols()) * impl().rows() * impl().planes());
  }

  /// Writes the bbox region of this view into dest (dest(0,0) gets pixel bbox.min()).
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    vw::rasterize(impl().prerasterize(bbox), dest, bbox);
  }

protected:
  // Views are values, but slicing one to its base is never meant.
  ImageViewBase() = default;
  ImageViewBase(ImageViewBase const&) = default;
  ImageViewBase& operator=(ImageViewBase const&) = default;
  ~ImageViewBase() = default;
};

template <class V> BBox2i bounding_box(ImageViewBase<V> const& view) {
  return BBox2i(0, 0, view.impl().cols(), view.impl().rows());
}

namespace detail {
/// Converts a pixel for assignment into a view of another pixel type (explicit conversions
/// of the pixel types: channel casts and color conversions).
template <class DstT, class SrcT> constexpr DstT convert_pixel_for_assignment(SrcT const& src) {
  if constexpr (std::is_same_v<std::remove_cvref_t<SrcT>, DstT>) return src;
  else return static_cast<DstT>(src);
}
} // namespace detail

} // namespace vw

#endif // VW_IMAGE_IMAGEVIEWBASE_H
