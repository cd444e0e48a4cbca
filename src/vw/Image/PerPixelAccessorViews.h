// Lazy views whose pixels are computed from a neighbourhood or from their position:
//
//   per_pixel_accessor_filter(v, f)   pixel (x, y, p) = f(accessor at (x, y, p) of v)
//   PixelIndexView(v)                 pixel (x, y, p) = Vector2(x, y), v's size
//
// The functor of per_pixel_accessor_filter takes a pixel accessor (table 14.1's cursor:
// advance(dx, dy), next_col(), *acc) placed on the pixel it computes, and declares the box
// of offsets it reads around it:
//
//   struct Sum3x3 {
//     BBox2i work_area() const { return BBox2i(-1, -1, 3, 3); }   // offsets -1..1
//     template <class AccT> float operator()(AccT acc) const {
//       float s = 0;
//       for (int dy = -1; dy <= 1; ++dy)
//         for (int dx = -1; dx <= 1; ++dx) s += *AccT(acc).advance(dx, dy);
//       return s;
//     }
//   };
//   ImageView<float> sums = per_pixel_accessor_filter(edge_extend(image, ZeroEdgeExtension()), Sum3x3());
//
// The functor is a template on the accessor: operator() of the view hands it the child's own
// accessor, prerasterize a raw-memory one over the tile's input. The child must be readable
// wherever the work area of a pixel reaches: edge_extend it when the functor reads across the
// border (an image in memory read outside is an ArgumentErr at rasterization).
#ifndef VW_IMAGE_PERPIXELACCESSORVIEWS_H
#define VW_IMAGE_PERPIXELACCESSORVIEWS_H

#include <vw/Core/Exception.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/ViewTraits.h>
#include <vw/Math/BBox.h>
#include <vw/Math/Vector.h>

#include <type_traits>
#include <utility>

namespace vw {

/// f(accessor of child at (x, y, p)) for every pixel; f declares `BBox2i work_area()`, the
/// offsets it reads around the pixel ((0, 0, 1, 1): the pixel alone).
template <class ViewT, class FuncT>
class UnaryPerPixelAccessorView : public ImageViewBase<UnaryPerPixelAccessorView<ViewT, FuncT>> {
  using child_accessor = decltype(std::declval<ViewT const&>().origin());

public:
  using result_type = std::remove_cvref_t<std::invoke_result_t<FuncT const&, child_accessor>>;
  using pixel_type = result_type;
  using prerasterize_type = BufferView<pixel_type>;

  UnaryPerPixelAccessorView(ViewT view, FuncT func = FuncT())
      : m_view(std::move(view)), m_func(std::move(func)) {
    if (m_func.work_area().empty())
      vw_throw(ArgumentErr() << "per_pixel_accessor_filter: the functor's work area is empty");
  }

  int32 cols() const { return m_view.cols(); }
  int32 rows() const { return m_view.rows(); }
  int32 planes() const { return m_view.planes(); }
  result_type operator()(int32 x, int32 y, int32 p = 0) const {
    return m_func(m_view.origin().advance(x, y, p));
  }

  /// The child pixels computing `out` reads: out widened by the work area.
  BBox2i source_bbox(BBox2i const& out) const {
    if (out.empty()) return BBox2i();
    BBox2i const wa = m_func.work_area();
    return BBox2i(out.min().x() + wa.min().x(), out.min().y() + wa.min().y(),
                  out.width() + wa.width() - 1, out.height() + wa.height() - 1);
  }

  /// Computes bbox into a buffer. The child is read once, over source_bbox(bbox) only: in
  /// place when it is memory, else rasterized there first (so a lazy child is evaluated once
  /// per input pixel, not once per read, and a tile reads only the input it needs).
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    ImageView<pixel_type> out = detail::scratch_image<pixel_type>(bbox.width(), bbox.height(), planes());
    BBox2i const need = source_bbox(bbox);
    if constexpr (HasStrides_v<ViewT>) {
      if (!need.empty() && !bounding_box(m_view).contains(need))
        vw_throw(ArgumentErr() << "per_pixel_accessor_filter: the work area reaches " << need
                               << ", outside the " << m_view.cols() << "x" << m_view.rows()
                               << " image (edge_extend it)");
      compute(out, bbox, [&](int32 x, int32 y, int32 p) { return m_view.origin().advance(x, y, p); });
    } else if (!need.empty()) {
      BufferView<typename ViewT::pixel_type> const src = make_buffer_view(m_view, need);
      ImageView<typename ViewT::pixel_type> const& buf = src.buffer();
      int32 const x0 = need.min().x(), y0 = need.min().y();
      compute(out, bbox, [&](int32 x, int32 y, int32 p) { return buf.origin().advance(x - x0, y - y0, p); });
    }
    return prerasterize_type(std::move(out), bbox.min().x(), bbox.min().y(), cols(), rows());
  }

  /// Reads its child around the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const {
    return reads_elsewhere(view_reads_memory(m_view, dest));
  }

  ViewT const& child() const { return m_view; }
  FuncT const& func() const { return m_func; }

private:
  template <class AccAt> void compute(ImageView<pixel_type> const& out, BBox2i const& bbox, AccAt acc_at) const {
    for (int32 p = 0; p < out.planes(); ++p)
      for (int32 j = 0; j < out.rows(); ++j) {
        int32 const y = bbox.min().y() + j;
        pixel_type* const row = &out(0, j, p);
        auto acc = acc_at(bbox.min().x(), y, p);
        for (int32 i = 0; i < out.cols(); ++i, acc.next_col()) row[i] = m_func(acc);
      }
  }

  ViewT m_view;
  FuncT m_func;
};

/// The view of f applied at every pixel's accessor (UnaryPerPixelAccessorView).
template <ImageViewConcept ViewT, class FuncT>
UnaryPerPixelAccessorView<ViewT, FuncT> per_pixel_accessor_filter(ViewT const& view, FuncT func) {
  return UnaryPerPixelAccessorView<ViewT, FuncT>(view, std::move(func));
}

/// An image whose pixel (x, y, p) is its position, Vector2(x, y), of the size of a view (or
/// of cols x rows x planes): the coordinates beside an image in binary_per_pixel_filter.
class PixelIndexView : public ImageViewBase<PixelIndexView> {
public:
  using pixel_type = Vector2;
  using result_type = Vector2;
  using prerasterize_type = PixelIndexView;

  PixelIndexView(int32 cols, int32 rows, int32 planes = 1) : m_cols(cols), m_rows(rows), m_planes(planes) {
    if (cols < 0 || rows < 0 || planes < 0)
      vw_throw(ArgumentErr() << "PixelIndexView: negative size " << cols << "x" << rows << "x" << planes);
  }
  template <ImageViewConcept V>
    requires(!std::is_same_v<std::remove_cvref_t<V>, PixelIndexView>)
  explicit PixelIndexView(V const& view) : PixelIndexView(view.cols(), view.rows(), view.planes()) {}

  int32 cols() const { return m_cols; }
  int32 rows() const { return m_rows; }
  int32 planes() const { return m_planes; }
  Vector2 operator()(int32 x, int32 y, int32 = 0) const { return Vector2(double(x), double(y)); }

  struct Row {
    double y;
    Vector2 operator[](int32 x) const { return Vector2(double(x), y); }
  };
  Row row(int32 y, int32 = 0) const { return Row{double(y)}; }

  prerasterize_type const& prerasterize(BBox2i const&) const { return *this; }
  /// Reads no memory at all.
  MemoryReads reads_memory(MemoryLayout const&) const { return MemoryReads::none; }

private:
  int32 m_cols, m_rows, m_planes;
};

} // namespace vw

#endif // VW_IMAGE_PERPIXELACCESSORVIEWS_H
