// BufferView<P>: pixels of one region of a larger image, held in an ImageView<P> and indexed
// in the larger image's coordinates. It is what prerasterize(bbox) returns when a view has to
// compute its pixels before they can be read (ImageViewRef, block caches, filters):
//
//   BufferView<float> b = make_buffer_view(expensive, BBox2i(100, 200, 64, 64));
//   b(130, 210) == expensive(130, 210);     // buffer()(30, 10)
//
// Only the pixels of bbox() exist; reading outside it is undefined. Rows are raw pointer rows
// whose offset is applied at indexing time (ptr[x - x0]), so no out-of-bounds pointer is ever
// formed, and the loops over them vectorize like those over an ImageView.
#ifndef VW_IMAGE_BUFFERVIEW_H
#define VW_IMAGE_BUFFERVIEW_H

#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/ViewTraits.h>

#include <cstddef>
#include <type_traits>

namespace vw {

/// A memory row whose index is shifted by x0: r[x] is ptr[x - x0].
template <class T> struct OffsetRow {
  static constexpr bool unit_stride = true;  // rasterize copies rows of the same type whole
  T* ptr;  // not __restrict: it may be read and written in place
  int32 x0;
  T& operator[](int32 x) const { return ptr[x - x0]; }
};

template <class PixelT> class BufferView : public ImageViewBase<BufferView<PixelT>> {
public:
  using pixel_type = PixelT;
  using result_type = PixelT&;
  using prerasterize_type = BufferView;

  BufferView() = default;
  /// `buffer` holds the pixels of the region of size buffer.cols() x buffer.rows() whose
  /// top-left pixel is (x0, y0) of an image of cols x rows.
  BufferView(ImageView<PixelT> buffer, int32 x0, int32 y0, int32 cols, int32 rows)
      : m_buffer(std::move(buffer)), m_x0(x0), m_y0(y0), m_cols(cols), m_rows(rows) {}
  /// The region is at bbox.min(); the image is just large enough to contain it.
  BufferView(ImageView<PixelT> buffer, BBox2i const& bbox)
      : BufferView(std::move(buffer), bbox.min().x(), bbox.min().y(), bbox.max().x(),
                   bbox.max().y()) {}

  /// The size of the image the region belongs to.
  int32 cols() const { return m_cols; }
  int32 rows() const { return m_rows; }
  int32 planes() const { return m_buffer.planes(); }

  PixelT& operator()(int32 x, int32 y, int32 p = 0) const { return m_buffer(x - m_x0, y - m_y0, p); }
  OffsetRow<PixelT> row(int32 y, int32 p = 0) const { return {&m_buffer(0, y - m_y0, p), m_x0}; }

  /// The region held, in image coordinates.
  BBox2i bbox() const { return BBox2i(m_x0, m_y0, m_buffer.cols(), m_buffer.rows()); }
  ImageView<PixelT> const& buffer() const { return m_buffer; }

  /// Reads the buffer at (x - x0, y - y0): pixel for pixel only when the region is at (0, 0).
  MemoryReads reads_memory(MemoryLayout const& dest) const {
    MemoryReads const r = m_buffer.reads_memory(dest);
    return (m_x0 == 0 && m_y0 == 0) ? r : reads_elsewhere(r);
  }

  prerasterize_type const& prerasterize(BBox2i const&) const { return *this; }

private:
  ImageView<PixelT> m_buffer;
  int32 m_x0 = 0, m_y0 = 0, m_cols = 0, m_rows = 0;
};

// A BufferView has raw rows but no strides (ViewTraits.h): it is only one region of its
// image, so crops, flips and transposes of it are lazy views.


/// The pixels of `view` over bbox, computed now (view.rasterize(buffer, bbox)), as a view in
/// view's coordinates.
template <ImageViewConcept V> BufferView<view_pixel_t<V>> make_buffer_view(V const& view, BBox2i const& bbox) {
  using P = view_pixel_t<V>;
  ImageView<P> buffer = detail::scratch_image<P>(bbox.width(), bbox.height(), view.planes());
  view.rasterize(buffer, bbox);
  return BufferView<P>(std::move(buffer), bbox.min().x(), bbox.min().y(), view.cols(), view.rows());
}

} // namespace vw

#endif // VW_IMAGE_BUFFERVIEW_H
