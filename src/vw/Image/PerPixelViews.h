// Lazy views that apply a function to every pixel of one or two views. Image math, pixel
// casts and color conversions are built on them; when rasterized, the function is inlined
// into the rasterizer's row loop, so a whole expression runs in one pass with no temporary.
// The function must compute from its pixel arguments alone (not read images it holds): the
// views tell the rasterizer they read their children pixel for pixel, so `a = f(a)` runs in
// place.
#ifndef VW_IMAGE_PERPIXELVIEWS_H
#define VW_IMAGE_PERPIXELVIEWS_H

#include <vw/Core/Exception.h>
#include <vw/Image/ImageViewBase.h>

#include <functional>
#include <type_traits>
#include <utility>

namespace vw {

/// f(view(x, y, p)) for every pixel.
template <class ViewT, class FuncT>
class UnaryPerPixelView : public ImageViewBase<UnaryPerPixelView<ViewT, FuncT>> {
  using child_result = decltype(std::declval<ViewT const&>()(0, 0, 0));

public:
  using result_type = std::remove_cvref_t<std::invoke_result_t<FuncT const&, child_result>>;
  using pixel_type = result_type;
  using prerasterize_type = UnaryPerPixelView<prerasterize_t<ViewT>, FuncT>;

  UnaryPerPixelView(ViewT view, FuncT func = FuncT())
      : m_view(std::move(view)), m_func(std::move(func)) {}

  int32 cols() const { return m_view.cols(); }
  int32 rows() const { return m_view.rows(); }
  int32 planes() const { return m_view.planes(); }
  result_type operator()(int32 x, int32 y, int32 p = 0) const { return m_func(m_view(x, y, p)); }

  // The row holds copies of the child's row and of the function, so the compiler sees that
  // stores to the destination cannot change them and keeps them in registers.
  template <class ChildRow> struct Row {
    ChildRow child;
    FuncT func;
    result_type operator[](int32 x) const { return func(child[x]); }
  };
  auto row(int32 y, int32 p = 0) const {
    return Row<decltype(m_view.row(y, p))>{m_view.row(y, p), m_func};
  }

  prerasterize_type prerasterize(BBox2i const& bbox) const {
    return prerasterize_type(m_view.prerasterize(bbox), m_func);
  }

  /// Pixel (x, y, p) reads only the child's pixel (x, y, p): the child's answer (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return view_reads_memory(m_view, dest); }

  ViewT const& child() const { return m_view; }
  FuncT const& func() const { return m_func; }

private:
  ViewT m_view;
  FuncT m_func;
};

/// f(a(x, y, p), b(x, y, p)) for every pixel; the two views must be the same size.
template <class View1T, class View2T, class FuncT>
class BinaryPerPixelView : public ImageViewBase<BinaryPerPixelView<View1T, View2T, FuncT>> {
  using result1 = decltype(std::declval<View1T const&>()(0, 0, 0));
  using result2 = decltype(std::declval<View2T const&>()(0, 0, 0));

public:
  using result_type = std::remove_cvref_t<std::invoke_result_t<FuncT const&, result1, result2>>;
  using pixel_type = result_type;
  using prerasterize_type = BinaryPerPixelView<prerasterize_t<View1T>, prerasterize_t<View2T>, FuncT>;

  BinaryPerPixelView(View1T a, View2T b, FuncT func = FuncT())
      : m_a(std::move(a)), m_b(std::move(b)), m_func(std::move(func)) {
    if (m_a.cols() != m_b.cols() || m_a.rows() != m_b.rows() || m_a.planes() != m_b.planes())
      vw_throw(ArgumentErr() << "Image operands of different sizes: " << m_a.cols() << "x"
                             << m_a.rows() << "x" << m_a.planes() << " and " << m_b.cols()
                             << "x" << m_b.rows() << "x" << m_b.planes());
  }

  int32 cols() const { return m_a.cols(); }
  int32 rows() const { return m_a.rows(); }
  int32 planes() const { return m_a.planes(); }
  result_type operator()(int32 x, int32 y, int32 p = 0) const {
    return m_func(m_a(x, y, p), m_b(x, y, p));
  }

  template <class Row1, class Row2> struct Row {
    Row1 a;
    Row2 b;
    FuncT func;
    result_type operator[](int32 x) const { return func(a[x], b[x]); }
  };
  auto row(int32 y, int32 p = 0) const {
    return Row<decltype(m_a.row(y, p)), decltype(m_b.row(y, p))>{m_a.row(y, p), m_b.row(y, p),
                                                                 m_func};
  }

  prerasterize_type prerasterize(BBox2i const& bbox) const {
    return prerasterize_type(m_a.prerasterize(bbox), m_b.prerasterize(bbox), m_func);
  }

  MemoryReads reads_memory(MemoryLayout const& dest) const {
    return view_reads_memory(m_a, dest) | view_reads_memory(m_b, dest);
  }

  View1T const& child1() const { return m_a; }
  View2T const& child2() const { return m_b; }
  FuncT const& func() const { return m_func; }

private:
  View1T m_a;
  View2T m_b;
  FuncT m_func;
};

/// The functions that make per-pixel views (argument order of the original API).
template <class FuncT, ImageViewConcept ViewT>
UnaryPerPixelView<ViewT, FuncT> per_pixel_filter(ViewT const& view, FuncT func) {
  return UnaryPerPixelView<ViewT, FuncT>(view, std::move(func));
}
template <class FuncT, ImageViewConcept View1T, ImageViewConcept View2T>
BinaryPerPixelView<View1T, View2T, FuncT> binary_per_pixel_filter(View1T const& a, View2T const& b,
                                                                  FuncT func) {
  return BinaryPerPixelView<View1T, View2T, FuncT>(a, b, std::move(func));
}

} // namespace vw

#endif // VW_IMAGE_PERPIXELVIEWS_H
