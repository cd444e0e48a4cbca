// ImageViewRef<P>: any view whose pixels convert to P, behind one non-template type. It holds
// a copy of the view (so a shallow copy for views over memory) behind a shared pointer to a
// virtual interface; copies of the ref share that copy. Views that keep children of unknown
// type (chapter 14.1's CorrelatorView) and the tools' entry points take ImageViewRefs, so a
// long expression is compiled once, where it is built, and not into every user.
//
//   ImageViewRef<float> r = per_pixel_filter(a, f);  // nothing computed yet
//   ImageView<float> out = r;                        // rasterized through the wrapped view
//
// The erased calls are coarse, so the rasterizer's inner loops stay raw pointer loops:
// - rasterize(dest, bbox) into an ImageView<P> or StridedView<P> is one virtual call, which
//   runs the wrapped view's own rasterize (other destinations go through prerasterize);
// - prerasterize(bbox) is one virtual call returning a BufferView, whose rows are pointers:
//   onto the wrapped view's own pixels when it is memory (an ImageView<P>, a block cache),
//   else onto a buffer the wrapped view is rasterized into over bbox;
// - row(y, p) on the ref itself fetches spans of up to row_chunk pixels per virtual call;
// - operator() is one virtual call per pixel (for random access, not for loops).
// A ref is read-only: its result_type is P by value. It gives the rasterizer the wrapped
// view's tile hint at run time (runtime_tile_hint, TileHint.h): a ref of a transform is cut
// into squares, a ref of a per-pixel view into bands.
//
// Real coordinates: r(0.5, 2.25) reaches the wrapped view's own real-coordinate access when
// it has one (an interpolate() view, another ref), so a ref over an interpolating view
// interpolates. Over any other view a non-integer position throws ArgumentErr rather than
// truncating; integer-valued real positions read the pixel.
#ifndef VW_IMAGE_IMAGEVIEWREF_H
#define VW_IMAGE_IMAGEVIEWREF_H

#include <vw/Image/BufferView.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/ViewTraits.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <type_traits>
#include <utility>

namespace vw {

template <class PixelT> class ImageViewRef;

namespace detail {
template <class T> struct IsImageViewRef : std::false_type {};
template <class P> struct IsImageViewRef<ImageViewRef<P>> : std::true_type {};
} // namespace detail

/// Views an ImageViewRef<P> can hold: every view whose pixels convert to P for assignment.
template <class V, class PixelT>
concept ViewConvertibleTo = ImageViewConcept<V> && requires(std::remove_cvref_t<V> const& v) {
  detail::convert_pixel_for_assignment<PixelT>(v(0, 0, 0));
};

template <class PixelT> class ImageViewRef : public ImageViewBase<ImageViewRef<PixelT>> {
public:
  using pixel_type = PixelT;
  using result_type = PixelT;
  using prerasterize_type = BufferView<PixelT>;

  /// The virtual interface the wrapped view is reached through.
  class Interface {
  public:
    virtual ~Interface() = default;
    virtual int32 cols() const = 0;
    virtual int32 rows() const = 0;
    virtual int32 planes() const = 0;
    virtual PixelT pixel(int32 x, int32 y, int32 p) const = 0;
    /// The wrapped view at a real position (see the top of this file).
    virtual PixelT pixel_at(double x, double y, int32 p) const = 0;
    /// out[i] = view(x0 + i, y, p) for i in [0, n).
    virtual void read_row(PixelT* out, int32 x0, int32 y, int32 n, int32 p) const = 0;
    /// The wrapped view's rasterize(dest, bbox).
    virtual void rasterize(ImageView<PixelT> const& dest, BBox2i const& bbox) const = 0;
    virtual void rasterize(StridedView<PixelT> const& dest, BBox2i const& bbox) const = 0;
    /// The wrapped view readable over bbox: its own prerasterize when that is already memory
    /// of PixelT (an ImageView, a block cache), else computed into a buffer.
    virtual BufferView<PixelT> prerasterize(BBox2i const& bbox) const = 0;
    /// The wrapped view's answer to reads_memory (Aliasing.h), for all of it or a region.
    virtual MemoryReads reads_memory(MemoryLayout const& dest) const = 0;
    virtual MemoryReads reads_memory(MemoryLayout const& dest, BBox2i const& region) const = 0;
    /// The wrapped view's tile hint (tile_hint_of, TileHint.h).
    virtual TileHint tile_hint() const = 0;
  };

  /// Pixels per virtual call of the row accessor (about 1 KiB of them, 4 to 64).
  static constexpr int32 row_chunk =
      int32(std::clamp<std::size_t>(1024 / sizeof(PixelT), 4, 64));

  /// Row accessor of the ref itself: keeps a chunk of the row and refills it through
  /// read_row when an index falls outside.
  class Row {
  public:
    Row(Interface const* impl, int32 y, int32 p, int32 cols)
        : m_impl(impl), m_y(y), m_p(p), m_cols(cols) {}
    PixelT operator[](int32 x) const {
      if (static_cast<uint32>(x - m_start) >= static_cast<uint32>(m_count)) [[unlikely]]
        refill(x);
      return m_chunk[x - m_start];
    }

  private:
    void refill(int32 x) const {
      m_start = x;
      m_count = std::max<int32>(1, std::min<int32>(row_chunk, m_cols - x));
      m_impl->read_row(m_chunk, x, m_y, m_count, m_p);
    }
    Interface const* m_impl;
    int32 m_y, m_p, m_cols;
    mutable int32 m_start = 0, m_count = 0;
    mutable PixelT m_chunk[row_chunk];
  };

  /// An empty (0 x 0) view.
  ImageViewRef() : ImageViewRef(ImageView<PixelT>()) {}

  /// Holds a copy of `view` (implicit, like the original: a view converts to a ref).
  template <class V>
    requires(ViewConvertibleTo<V, PixelT> && !std::is_same_v<std::remove_cvref_t<V>, ImageViewRef>)
  ImageViewRef(V const& view)
      : m_impl(std::make_shared<Holder<std::remove_cvref_t<V>> const>(view)),
        m_cols(m_impl->cols()), m_rows(m_impl->rows()), m_planes(m_impl->planes()) {}

  ImageViewRef(ImageViewRef const&) = default;
  ImageViewRef(ImageViewRef&&) noexcept = default;
  ImageViewRef& operator=(ImageViewRef const&) = default;
  ImageViewRef& operator=(ImageViewRef&&) noexcept = default;

  int32 cols() const { return m_cols; }
  int32 rows() const { return m_rows; }
  int32 planes() const { return m_planes; }
  PixelT operator()(int32 x, int32 y, int32 p = 0) const { return m_impl->pixel(x, y, p); }
  /// The pixel at a real position: interpolated when the wrapped view interpolates.
  template <class X, class Y>
    requires(std::is_arithmetic_v<X> && std::is_arithmetic_v<Y> &&
             (std::is_floating_point_v<X> || std::is_floating_point_v<Y>))
  PixelT operator()(X x, Y y, int32 p = 0) const {
    return m_impl->pixel_at(double(x), double(y), p);
  }
  static constexpr bool real_coordinates = true;
  Row row(int32 y, int32 p = 0) const { return Row(m_impl.get(), y, p, m_cols); }

  /// The wrapped view over bbox as memory: the wrapped view's own memory when it has some
  /// (an ImageView<P>, a block cache of P), else computed now into a buffer (reused per
  /// thread when free).
  prerasterize_type prerasterize(BBox2i const& bbox) const { return m_impl->prerasterize(bbox); }
  MemoryReads reads_memory(MemoryLayout const& dest) const { return m_impl->reads_memory(dest); }
  MemoryReads reads_memory(MemoryLayout const& dest, BBox2i const& region) const {
    return m_impl->reads_memory(dest, region);
  }
  /// The wrapped view's tile hint, which the rasterizer cuts the ref's output by (TileHint.h).
  TileHint runtime_tile_hint() const { return m_impl->tile_hint(); }

  void rasterize(ImageView<PixelT> const& dest, BBox2i const& bbox) const {
    m_impl->rasterize(dest, bbox);
  }
  void rasterize(StridedView<PixelT> const& dest, BBox2i const& bbox) const {
    m_impl->rasterize(dest, bbox);
  }
  /// Any other destination: the default, through prerasterize (ImageViewBase).
  using ImageViewBase<ImageViewRef<PixelT>>::rasterize;

  /// The wrapped view, when it has type V (else nullptr).
  template <class V> V const* target() const {
    auto const* holder = dynamic_cast<Holder<V> const*>(m_impl.get());
    return holder ? &holder->view : nullptr;
  }
  Interface const& interface() const { return *m_impl; }

private:
  template <class V> class Holder final : public Interface {
  public:
    explicit Holder(V const& v) : view(v) {}
    int32 cols() const override { return view.cols(); }
    int32 rows() const override { return view.rows(); }
    int32 planes() const override { return view.planes(); }
    PixelT pixel(int32 x, int32 y, int32 p) const override {
      return detail::convert_pixel_for_assignment<PixelT>(view(x, y, p));
    }
    PixelT pixel_at(double x, double y, int32 p) const override {
      if constexpr (HasRealCoordinates<V>) {
        return detail::convert_pixel_for_assignment<PixelT>(view(x, y, p));
      } else {
        if (!(x == std::floor(x) && y == std::floor(y) && std::abs(x) < 2147483648.0 && std::abs(y) < 2147483648.0))
          vw_throw(ArgumentErr() << "ImageViewRef: the wrapped view has no sub-pixel access, so (" << x << ", "
                                 << y << ") is not a position it can read; wrap interpolate(view) instead");
        return pixel(int32(x), int32(y), p);
      }
    }
    void read_row(PixelT* out, int32 x0, int32 y, int32 n, int32 p) const override {
      auto const r = view.row(y, p);
      for (int32 i = 0; i < n; ++i) out[i] = detail::convert_pixel_for_assignment<PixelT>(r[x0 + i]);
    }
    void rasterize(ImageView<PixelT> const& dest, BBox2i const& bbox) const override {
      view.rasterize(dest, bbox);
    }
    void rasterize(StridedView<PixelT> const& dest, BBox2i const& bbox) const override {
      view.rasterize(dest, bbox);
    }
    BufferView<PixelT> prerasterize(BBox2i const& bbox) const override {
      using Pre = std::remove_cvref_t<decltype(view.prerasterize(bbox))>;
      if constexpr (std::is_same_v<Pre, BufferView<PixelT>>) {
        return view.prerasterize(bbox);
      } else if constexpr (std::is_same_v<Pre, ImageView<PixelT>>) {
        return BufferView<PixelT>(view.prerasterize(bbox), 0, 0, view.cols(), view.rows());
      } else {
        ImageView<PixelT> buffer = detail::scratch_image<PixelT>(bbox.width(), bbox.height(), view.planes());
        view.rasterize(buffer, bbox);
        return BufferView<PixelT>(std::move(buffer), bbox.min().x(), bbox.min().y(), view.cols(),
                                  view.rows());
      }
    }
    MemoryReads reads_memory(MemoryLayout const& dest) const override { return view_reads_memory(view, dest); }
    MemoryReads reads_memory(MemoryLayout const& dest, BBox2i const& region) const override {
      return view_reads_memory(view, dest, region);
    }
    TileHint tile_hint() const override { return tile_hint_of(view); }
    V view;
  };

  std::shared_ptr<Interface const> m_impl;
  int32 m_cols, m_rows, m_planes;
};

template <class P> struct PrefersDirectRasterize<ImageViewRef<P>> : std::true_type {};

} // namespace vw

#endif // VW_IMAGE_IMAGEVIEWREF_H
