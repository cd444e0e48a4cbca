// Edge extension: what an image holds outside its bounds (table 4.2). Each mode is a type
// whose object is passed as the last argument of the filters and transforms:
//
//   gaussian_filter(image, 3.0, ZeroEdgeExtension());
//   auto wide = edge_extend(image, ReflectEdgeExtension());      // same size, but
//   ImageView<float> framed = crop(wide, -10, -10, cols + 20, rows + 20);   // croppable anywhere
//
//   mode                     pixel -2 -1 | 0 1 2 3 | 4 5 of a 4-pixel row
//   ConstantEdgeExtension          0  0 | 0 1 2 3 | 3 3   nearest edge pixel (the filters' default)
//   ZeroEdgeExtension              z  z | 0 1 2 3 | z z   zero (pixel_type{})
//   ReflectEdgeExtension           2  1 | 0 1 2 3 | 2 1   mirrored about the edge pixel
//   SymmetricEdgeExtension         1  0 | 0 1 2 3 | 3 2   mirrored, edge pixel repeated
//   PeriodicEdgeExtension          2  3 | 0 1 2 3 | 0 1   the image repeated
//   NoEdgeExtension               undefined: the caller promises to stay inside
//
// (OpenCV names: BORDER_REPLICATE, BORDER_CONSTANT with 0, BORDER_REFLECT_101,
// BORDER_REFLECT, BORDER_WRAP.) Reading outside an empty image is an ArgumentErr except
// with zero extension.
#ifndef VW_IMAGE_EDGEEXTENSION_H
#define VW_IMAGE_EDGEEXTENSION_H

#include <vw/Core/Exception.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/Rasterize.h>
#include <vw/Math/BBox.h>

#include <algorithm>
#include <concepts>
#include <type_traits>
#include <vector>

namespace vw {

/// Each mode maps an index i of a row or column of n pixels to the index it reads, or -1
/// for "zero". map() is only called with n > 0.
struct ConstantEdgeExtension {
  static constexpr int32 map(int32 i, int32 n) { return i < 0 ? 0 : i >= n ? n - 1 : i; }
};
struct ZeroEdgeExtension {
  static constexpr int32 map(int32 i, int32 n) { return i < 0 || i >= n ? -1 : i; }
};
struct ReflectEdgeExtension {
  static constexpr int32 map(int32 i, int32 n) {
    if (i >= 0 && i < n) return i;
    if (n == 1) return 0;
    int64 const period = 2 * int64(n) - 2;
    int64 m = int64(i) % period;
    if (m < 0) m += period;
    return int32(m < n ? m : period - m);
  }
};
struct SymmetricEdgeExtension {
  static constexpr int32 map(int32 i, int32 n) {
    if (i >= 0 && i < n) return i;
    int64 const period = 2 * int64(n);
    int64 m = int64(i) % period;
    if (m < 0) m += period;
    return int32(m < n ? m : period - 1 - m);
  }
};
struct PeriodicEdgeExtension {
  static constexpr int32 map(int32 i, int32 n) {
    if (i >= 0 && i < n) return i;
    int32 m = i % n;
    return m < 0 ? m + n : m;
  }
};
/// No extension: reads outside the image are the caller's bug (views skip all checks).
struct NoEdgeExtension {
  static constexpr int32 map(int32 i, int32) { return i; }
};

template <class T>
concept EdgeExtensionMode = requires(int32 i) {
  { T::map(i, i) } -> std::convertible_to<int32>;
};

/// `child` extended beyond its bounds by EdgeT. It has the child's size unless a window is
/// given, and can be read (and cropped) at any coordinates.
template <class ViewT, EdgeExtensionMode EdgeT>
class EdgeExtensionView : public ImageViewBase<EdgeExtensionView<ViewT, EdgeT>> {
public:
  using pixel_type = typename ViewT::pixel_type;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;

  /// The window (x0, y0, cols, rows) of the extended plane is what cols()/rows() report;
  /// pixel (0, 0) of this view is (x0, y0) of the child.
  EdgeExtensionView(ViewT child, int32 x0, int32 y0, int32 cols, int32 rows)
      : m_child(std::move(child)), m_x0(x0), m_y0(y0), m_cols(cols), m_rows(rows) {
    if (cols < 0 || rows < 0)
      vw_throw(ArgumentErr() << "edge_extend: negative size " << cols << "x" << rows);
    if (!std::is_same_v<EdgeT, ZeroEdgeExtension> && (m_child.cols() == 0 || m_child.rows() == 0) &&
        cols > 0 && rows > 0)
      vw_throw(ArgumentErr() << "edge_extend: an empty image has no edge to extend");
  }
  explicit EdgeExtensionView(ViewT child)
      : EdgeExtensionView(child, 0, 0, child.cols(), child.rows()) {}

  int32 cols() const { return m_cols; }
  int32 rows() const { return m_rows; }
  int32 planes() const { return m_child.planes(); }

  pixel_type operator()(int32 x, int32 y, int32 p = 0) const {
    int32 const cx = EdgeT::map(x + m_x0, m_child.cols()), cy = EdgeT::map(y + m_y0, m_child.rows());
    if (cx < 0 || cy < 0) return pixel_type{};
    return m_child(cx, cy, p);
  }

  /// Row accessor: inside the child's columns it reads the child's row directly.
  template <class ChildRow> struct Row {
    ChildRow child;
    int32 dx, n;
    bool zero_row;
    pixel_type operator[](int32 x) const {
      int32 const cx = x + dx;
      if (cx >= 0 && cx < n) [[likely]] return zero_row ? pixel_type{} : pixel_type(child[cx]);
      int32 const m = EdgeT::map(cx, n);
      return (m < 0 || zero_row) ? pixel_type{} : pixel_type(child[m]);
    }
  };
  auto row(int32 y, int32 p = 0) const {
    int32 const cy = EdgeT::map(y + m_y0, std::max(m_child.rows(), int32(1)));
    bool const zero = cy < 0 || m_child.rows() == 0;
    auto r = m_child.row(zero ? 0 : cy, p);
    return Row<decltype(r)>{r, m_x0, m_child.cols(), zero};
  }

  /// The child region the pixels of `out` (in this view's coordinates) read.
  BBox2i source_bbox(BBox2i const& out) const {
    if (out.empty()) return BBox2i();
    auto [x_lo, x_hi] = mapped_range(out.min().x() + m_x0, out.max().x() + m_x0, m_child.cols());
    auto [y_lo, y_hi] = mapped_range(out.min().y() + m_y0, out.max().y() + m_y0, m_child.rows());
    if (x_lo >= x_hi || y_lo >= y_hi) return BBox2i();
    return BBox2i(x_lo, y_lo, x_hi - x_lo, y_hi - y_lo);
  }

  /// Computes the child over source_bbox(bbox) once, then gathers the extended pixels from
  /// it with per-row and per-column index tables (no per-pixel mapping inside the image).
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    ImageView<pixel_type> buffer = detail::scratch_image<pixel_type>(bbox.width(), bbox.height(), planes());
    fill(buffer, bbox);
    return prerasterize_type(std::move(buffer), bbox.min().x(), bbox.min().y(), cols(), rows());
  }

  /// Reads its child at other positions than the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_child, dest)); }
  ViewT const& child() const { return m_child; }

private:
  /// [lo, hi) of the child indices that indices [a, b) map to.
  static std::pair<int32, int32> mapped_range(int32 a, int32 b, int32 n) {
    if (n <= 0) return {0, 0};
    if constexpr (std::is_same_v<EdgeT, ConstantEdgeExtension> || std::is_same_v<EdgeT, ZeroEdgeExtension>) {
      int32 const lo = std::clamp(a, 0, n), hi = std::clamp(b, 0, n);
      if constexpr (std::is_same_v<EdgeT, ConstantEdgeExtension>) {
        if (b <= 0) return {0, 1};
        if (a >= n) return {n - 1, n};
      }
      return {lo, hi};
    } else if constexpr (std::is_same_v<EdgeT, NoEdgeExtension>) {
      return {a, b};
    } else {
      if (a >= 0 && b <= n) return {a, b};
      if (int64(b) - a >= 2 * int64(n)) return {0, n};
      int32 lo = n, hi = 0;
      for (int32 i = a; i < b; ++i) {
        int32 const m = EdgeT::map(i, n);
        lo = std::min(lo, m);
        hi = std::max(hi, m + 1);
      }
      return {lo, hi};
    }
  }

  void fill(ImageView<pixel_type> const& buffer, BBox2i const& bbox) const {
    int32 const w = bbox.width(), h = bbox.height();
    if (w == 0 || h == 0) return;
    BBox2i const src = source_bbox(bbox);
    if (src.empty()) {  // all zero
      for (int32 p = 0; p < planes(); ++p)
        for (int32 j = 0; j < h; ++j) std::fill_n(&buffer(0, j, p), w, pixel_type{});
      return;
    }
    auto const child = m_child.prerasterize(src);
    std::vector<int32> xs(w);
    for (int32 k = 0; k < w; ++k) xs[k] = EdgeT::map(bbox.min().x() + k + m_x0, m_child.cols());
    // Columns [ka, kb) read the child's columns one to one.
    int32 const ka = std::clamp(-(bbox.min().x() + m_x0), 0, w);
    int32 const kb = std::clamp(m_child.cols() - (bbox.min().x() + m_x0), ka, w);
    int32 const cx0 = bbox.min().x() + m_x0;
    for (int32 p = 0; p < planes(); ++p)
      for (int32 j = 0; j < h; ++j) {
        pixel_type* out = &buffer(0, j, p);
        int32 const cy = EdgeT::map(bbox.min().y() + j + m_y0, m_child.rows());
        if (cy < 0) {
          std::fill_n(out, w, pixel_type{});
          continue;
        }
        auto const r = child.row(cy, p);
        for (int32 k = 0; k < ka; ++k) out[k] = xs[k] < 0 ? pixel_type{} : pixel_type(r[xs[k]]);
        for (int32 k = ka; k < kb; ++k) out[k] = r[cx0 + k];
        for (int32 k = kb; k < w; ++k) out[k] = xs[k] < 0 ? pixel_type{} : pixel_type(r[xs[k]]);
      }
  }

  ViewT m_child;
  int32 m_x0, m_y0, m_cols, m_rows;
};

/// The view extended by `mode`, the same size as the view (crop it anywhere to see more).
template <ImageViewConcept V, EdgeExtensionMode EdgeT>
EdgeExtensionView<V, EdgeT> edge_extend(V const& view, EdgeT) {
  return EdgeExtensionView<V, EdgeT>(view);
}
/// The window (x, y, cols, rows) of the view extended by `mode`.
template <ImageViewConcept V, EdgeExtensionMode EdgeT>
EdgeExtensionView<V, EdgeT> edge_extend(V const& view, int32 x, int32 y, int32 cols, int32 rows, EdgeT) {
  return EdgeExtensionView<V, EdgeT>(view, x, y, cols, rows);
}
template <ImageViewConcept V, EdgeExtensionMode EdgeT>
EdgeExtensionView<V, EdgeT> edge_extend(V const& view, BBox2i const& window, EdgeT mode) {
  return edge_extend(view, window.min().x(), window.min().y(), window.width(), window.height(), mode);
}
/// Constant extension, the default.
template <ImageViewConcept V> EdgeExtensionView<V, ConstantEdgeExtension> edge_extend(V const& view) {
  return EdgeExtensionView<V, ConstantEdgeExtension>(view);
}

} // namespace vw

#endif // VW_IMAGE_EDGEEXTENSION_H
