// Images in memory: ImageView<P>, the owning, resizable, reference-counted image, and
// StridedView<P>, a writable window onto such memory (a crop, a transpose, a channel ...)
// described by three strides, that shares ownership of the pixels.
//
//   ImageView<PixelRGB<float>> a(640, 480);   // zero pixels
//   ImageView<PixelRGB<float>> b = a;         // shallow: same pixels
//   b = copy(a);                              // deep (copy() lives in Algorithms.h)
//   a = some_view;                            // resizes a if needed, then rasterizes
//
// Assigning a view that reads `a` itself (a = transpose(a), a = gaussian_filter(a, 3)) gives
// the pixels a fresh image would get: the rasterizer sees the overlap and goes through a
// temporary (Rasterize.h, Aliasing.h); a's buffer stays the same one.
#ifndef VW_IMAGE_IMAGEVIEW_H
#define VW_IMAGE_IMAGEVIEW_H

#include <vw/Core/Exception.h>
#include <vw/Image/ImageBuffer.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/ViewTraits.h>

#include <cstddef>
#include <memory>
#include <type_traits>

namespace vw {

/// Row of memory with unit column stride: a plain pointer, so loops over it vectorize. Not
/// __restrict: an in-place update (a = a * 2 + b) reads and writes one buffer through two rows.
template <class T> struct ContiguousRow {
  static constexpr bool unit_stride = true;  // rasterize copies rows of the same type whole
  T* ptr;
  T& operator[](int32 x) const { return ptr[x]; }
};

/// Row of memory with a run-time column stride.
template <class T> struct StridedRow {
  T* ptr;
  std::ptrdiff_t cstride;
  T& operator[](int32 x) const { return ptr[x * cstride]; }
};

/// Cursor over memory pixels (table 14.1's pixel accessor).
template <class T> class MemoryPixelAccessor {
public:
  MemoryPixelAccessor(T* ptr, std::ptrdiff_t cstride, std::ptrdiff_t rstride, std::ptrdiff_t pstride)
      : m_ptr(ptr), m_cstride(cstride), m_rstride(rstride), m_pstride(pstride) {}
  MemoryPixelAccessor& next_col() { m_ptr += m_cstride; return *this; }
  MemoryPixelAccessor& prev_col() { m_ptr -= m_cstride; return *this; }
  MemoryPixelAccessor& next_row() { m_ptr += m_rstride; return *this; }
  MemoryPixelAccessor& prev_row() { m_ptr -= m_rstride; return *this; }
  MemoryPixelAccessor& next_plane() { m_ptr += m_pstride; return *this; }
  MemoryPixelAccessor& prev_plane() { m_ptr -= m_pstride; return *this; }
  MemoryPixelAccessor& advance(int32 dx, int32 dy, int32 dp = 0) {
    m_ptr += dx * m_cstride + dy * m_rstride + dp * m_pstride;
    return *this;
  }
  T& operator*() const { return *m_ptr; }

private:
  T* m_ptr;
  std::ptrdiff_t m_cstride, m_rstride, m_pstride;
};

template <class PixelT> class StridedView;

namespace detail {
/// What data() of an image of zero pixels points at (ImageView::set_size).
alignas(64) inline unsigned char empty_image_storage[64] = {};
} // namespace detail

/// An image in memory: cols x rows pixels in each of `planes` planes, stored row-major and
/// contiguous. Copies are shallow; the pixels live until the last view of them goes.
template <class PixelT> class ImageView : public ImageViewBase<ImageView<PixelT>> {
public:
  using pixel_type = PixelT;
  using result_type = PixelT&;
  using iterator = PixelT*;
  using const_iterator = PixelT const*;
  using pixel_accessor = MemoryPixelAccessor<PixelT>;
  using prerasterize_type = ImageView;

  ImageView() = default;
  /// cols x rows (x planes) zero pixels.
  ImageView(int32 cols, int32 rows, int32 planes = 1) { set_size(cols, rows, planes); }
  /// cols x rows x planes pixels at `data`, whose memory `owner` keeps alive (the rasterizer's
  /// scratch images, detail::scratch_image); the pixels are what is there.
  ImageView(std::shared_ptr<void> owner, PixelT* data, int32 cols, int32 rows, int32 planes)
      : m_buffer(std::move(owner)), m_data(data), m_cols(cols), m_rows(rows), m_planes(planes) {}
  ImageView(ImageView const&) = default;
  ImageView(ImageView&&) noexcept = default;
  ImageView& operator=(ImageView const&) = default;  // shallow, like the copy
  ImageView& operator=(ImageView&&) noexcept = default;

  /// Rasterizes any view (deep, converting pixels if the types differ).
  template <ImageViewConcept V>
    requires(!std::is_same_v<std::remove_cvref_t<V>, ImageView>)
  ImageView(V const& view) {
    *this = view;
  }

  /// Resizes to the view's size if needed (never reallocating when the size already
  /// matches, so a loop can reuse one destination) and rasterizes it, tile by tile in
  /// parallel on the Core thread pool. When the size matches and the view reads these pixels
  /// other than pixel for pixel, it is rasterized into a temporary first and copied here
  /// (the buffer stays the same one, so other views sharing it see the result).
  template <ImageViewConcept V>
    requires(!std::is_same_v<std::remove_cvref_t<V>, ImageView>)
  ImageView& operator=(V const& view) {
    bool const fresh = view.cols() != m_cols || view.rows() != m_rows || view.planes() != m_planes;
    set_size(view.cols(), view.rows(), view.planes());
    if (fresh) detail::rasterize_tiles(view, *this, {});  // new memory: nothing reads it
    else vw::rasterize(view, *this);
    return *this;
  }

  int32 cols() const { return m_cols; }
  int32 rows() const { return m_rows; }
  int32 planes() const { return m_planes; }

  /// Destructive resize to new zeroed memory; when the size is unchanged nothing happens (the
  /// pixels stay as they are, so a reused destination is not reallocated).
  void set_size(int32 cols, int32 rows, int32 planes = 1) {
    if (cols == m_cols && rows == m_rows && planes == m_planes) return;
    if (cols < 0 || rows < 0 || planes < 0)
      vw_throw(ArgumentErr() << "ImageView::set_size: negative size " << cols << "x" << rows
                             << "x" << planes);
    std::size_t count = 0;
    bool const overflow =
        __builtin_mul_overflow(std::size_t(cols), std::size_t(rows), &count) ||
        __builtin_mul_overflow(count, std::size_t(planes), &count);
    if (overflow || count > detail::max_image_buffer_bytes / sizeof(PixelT))
      vw_throw(ArgumentErr() << "ImageView::set_size: " << cols << "x" << rows << "x" << planes
                             << " pixels is too large");
    if (count == 0) {
      // An empty image holds no memory: the old pixels go now (unless another view shares
      // them). data() points at a static, never-read sentinel, so address arithmetic on an
      // empty image (a row pointer, an empty crop) stays defined.
      m_buffer.reset();
      m_data = reinterpret_cast<PixelT*>(detail::empty_image_storage);
    } else if constexpr (std::is_trivially_copyable_v<PixelT>) {
      // Zero bytes are the zero pixel for every pixel type of the library.
      m_buffer = detail::allocate_zeroed_pixels(count * sizeof(PixelT));
      m_data = static_cast<PixelT*>(m_buffer.get());
    } else {
      auto array = std::shared_ptr<PixelT[]>(new PixelT[count]());
      m_data = array.get();
      m_buffer = std::shared_ptr<void>(array, array.get());
    }
    m_cols = cols;
    m_rows = rows;
    m_planes = planes;
  }
  void reset() { *this = ImageView(); }

  PixelT& operator()(int32 x, int32 y, int32 p = 0) const {
    return m_data[(std::ptrdiff_t(p) * m_rows + y) * m_cols + x];
  }
  ContiguousRow<PixelT> row(int32 y, int32 p = 0) const { return {&(*this)(0, y, p)}; }
  pixel_accessor origin() const { return {m_data, 1, m_cols, std::ptrdiff_t(m_cols) * m_rows}; }

  PixelT* data() const { return m_data; }
  iterator begin() const { return m_data; }
  iterator end() const { return m_data + std::ptrdiff_t(m_cols) * m_rows * m_planes; }
  std::ptrdiff_t cstride() const { return 1; }
  std::ptrdiff_t rstride() const { return m_cols; }
  std::ptrdiff_t pstride() const { return std::ptrdiff_t(m_cols) * m_rows; }
  /// True when this view's pixels are shared with no other view.
  bool unique() const { return m_buffer.use_count() == 1; }
  std::shared_ptr<void> const& buffer() const { return m_buffer; }

  /// Where the pixels are, and how this view reads a destination's memory (Aliasing.h).
  MemoryLayout memory_layout() const {
    return MemoryLayout::of(m_data, m_cols, m_rows, m_planes, cstride(), rstride(), pstride());
  }
  MemoryReads reads_memory(MemoryLayout const& dest) const { return memory_reads(memory_layout(), dest); }

  prerasterize_type const& prerasterize(BBox2i const&) const { return *this; }

  /// This image as a strided window (the form crop, transpose and friends return).
  operator StridedView<PixelT>() const;

private:
  std::shared_ptr<void> m_buffer;
  PixelT* m_data = nullptr;
  int32 m_cols = 0, m_rows = 0, m_planes = 0;
};

/// A window onto memory pixels with arbitrary strides (in pixels; negative ones flip). It is
/// writable but not resizable: assigning a view of another size throws ArgumentErr. Copies
/// are shallow; assignment writes pixels (`crop(big, 10, 10, 4, 4) = small;`).
template <class PixelT> class StridedView : public ImageViewBase<StridedView<PixelT>> {
public:
  using pixel_type = std::remove_const_t<PixelT>;
  using result_type = PixelT&;
  using pixel_accessor = MemoryPixelAccessor<PixelT>;
  using prerasterize_type = StridedView;

  StridedView(std::shared_ptr<void> owner, PixelT* origin, int32 cols, int32 rows, int32 planes,
              std::ptrdiff_t cstride, std::ptrdiff_t rstride, std::ptrdiff_t pstride)
      : m_owner(std::move(owner)), m_origin(origin), m_cols(cols), m_rows(rows),
        m_planes(planes), m_cstride(cstride), m_rstride(rstride), m_pstride(pstride) {}
  StridedView(StridedView const&) = default;

  /// Writes the pixels of `view` here; ArgumentErr if the sizes differ.
  template <ImageViewConcept V> StridedView const& operator=(V const& view) const {
    if (view.cols() != m_cols || view.rows() != m_rows || view.planes() != m_planes)
      vw_throw(ArgumentErr() << "Cannot assign a " << view.cols() << "x" << view.rows() << "x"
                             << view.planes() << " view to a non-resizable " << m_cols << "x"
                             << m_rows << "x" << m_planes << " view");
    vw::rasterize(view, *this);
    return *this;
  }
  StridedView const& operator=(StridedView const& view) const {
    return this->operator= <StridedView>(view);
  }

  int32 cols() const { return m_cols; }
  int32 rows() const { return m_rows; }
  int32 planes() const { return m_planes; }
  PixelT& operator()(int32 x, int32 y, int32 p = 0) const {
    return m_origin[x * m_cstride + y * m_rstride + p * m_pstride];
  }
  StridedRow<PixelT> row(int32 y, int32 p = 0) const { return {&(*this)(0, y, p), m_cstride}; }
  pixel_accessor origin() const { return {m_origin, m_cstride, m_rstride, m_pstride}; }

  PixelT* data() const { return m_origin; }
  std::ptrdiff_t cstride() const { return m_cstride; }
  std::ptrdiff_t rstride() const { return m_rstride; }
  std::ptrdiff_t pstride() const { return m_pstride; }
  std::shared_ptr<void> const& owner() const { return m_owner; }

  MemoryLayout memory_layout() const {
    return MemoryLayout::of(m_origin, m_cols, m_rows, m_planes, m_cstride, m_rstride, m_pstride);
  }
  MemoryReads reads_memory(MemoryLayout const& dest) const { return memory_reads(memory_layout(), dest); }

  prerasterize_type const& prerasterize(BBox2i const&) const { return *this; }

private:
  std::shared_ptr<void> m_owner;
  PixelT* m_origin;
  int32 m_cols, m_rows, m_planes;
  std::ptrdiff_t m_cstride, m_rstride, m_pstride;
};

template <class PixelT> ImageView<PixelT>::operator StridedView<PixelT>() const {
  return StridedView<PixelT>(m_buffer, m_data, m_cols, m_rows, m_planes, 1, rstride(), pstride());
}

// Their traits (HasRawRows, HasStrides) are declared in ViewTraits.h.

} // namespace vw

#endif // VW_IMAGE_IMAGEVIEW_H
