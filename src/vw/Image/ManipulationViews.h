// The lazy views behind the functions of Manipulation.h, used when their argument has no
// strides (HasStrides, ViewTraits.h: a lazy view, or a BufferView; over an ImageView or a
// StridedView those functions return a StridedView instead, which is pure stride arithmetic). Each view remaps coordinates in operator() and row(), and states in
// one small member function, source_bbox(out), which region of its child an output region
// reads; prerasterize(bbox) asks the child for exactly that region.
//
//   DihedralView<V, Swap, FlipX, FlipY>   the eight axis permutations/flips (aliases below:
//                                         TransposeView, FlipVerticalView, FlipHorizontalView,
//                                         Rotate180View, Rotate90CWView, Rotate90CCWView)
//   CropView<V>                           a window, which may extend past the child's edges
//                                         (reading there is the child's business)
//   SubsampleView<V>                      every xfac-th column of every yfac-th row
//   SelectPlaneView<V>                    one plane
//   SelectChannelView<V>                  one channel, as a view of the channel type
//   ChannelsToPlanesView<V>               channel c of plane p becomes plane p * N + c
//   PlanesToChannelsView<V, PixelT>       N planes become the N channels of PixelT (read-only)
//
// Writability: a lazy view is writable exactly when its child is (its result_type is then a
// reference into the child). A writable lazy view assigns like a StridedView: the source must
// have its size (ArgumentErr otherwise) and is rasterized through the view into the child.
// Over a read-only child (a per-pixel filter, say) the views are read-only and assigning to
// them does not compile.
#ifndef VW_IMAGE_MANIPULATION_VIEWS_H
#define VW_IMAGE_MANIPULATION_VIEWS_H

#include <vw/Core/Exception.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/PixelTypeInfo.h>
#include <vw/Image/Rasterize.h>

#include <array>
#include <cstddef>
#include <type_traits>
#include <utility>

namespace vw {

namespace detail {

/// What V::operator()(x, y, p) returns, exactly.
template <class V> using view_result_t = decltype(std::declval<V const&>()(0, 0, 0));

/// True when the child's pixels can be assigned through a lazy view of it.
template <class V>
inline constexpr bool IsWritableResult_v =
    std::is_lvalue_reference_v<view_result_t<V>> &&
    !std::is_const_v<std::remove_reference_t<view_result_t<V>>>;

/// Writes src through the writable view dest, which must have src's size.
template <class DestT, class SrcT> void assign_through_view(DestT const& dest, SrcT const& src) {
  if (src.cols() != dest.cols() || src.rows() != dest.rows() || src.planes() != dest.planes())
    vw_throw(ArgumentErr() << "Cannot assign a " << src.cols() << "x" << src.rows() << "x"
                           << src.planes() << " view to a non-resizable " << dest.cols() << "x"
                           << dest.rows() << "x" << dest.planes() << " view");
  rasterize(src, dest);
}

/// An empty box stays empty (its corners are sentinels; no arithmetic on them).
inline BBox2i box_from_ranges(int32 x0, int32 x1, int32 y0, int32 y1) {
  return BBox2i(x0, y0, x1 - x0, y1 - y0);
}

} // namespace detail

// Declares the assignment of a lazy view: writes pixels when the child is writable, and is
// not viable (so `view = ...` fails to compile) when it is not.
#define VW_LAZY_VIEW_ASSIGNMENT(ViewName)                                                  \
  ViewName(ViewName const&) = default;                                                     \
  template <ImageViewConcept SrcT>                                                         \
    requires(kWritable && !std::is_same_v<SrcT, ViewName>)                                 \
  ViewName const& operator=(SrcT const& src) const {                                       \
    detail::assign_through_view(*this, src);                                               \
    return *this;                                                                          \
  }                                                                                        \
  ViewName const& operator=(ViewName const& src) const                                     \
    requires(kWritable)                                                                    \
  {                                                                                        \
    detail::assign_through_view(*this, src);                                               \
    return *this;                                                                          \
  }

// ---- Transpose, flips and rotations by 90 degrees -------------------------------------

/// out(x, y) = child(sx, sy) where (u, v) = Swap ? (y, x) : (x, y),
/// sx = FlipX ? W - 1 - u : u and sy = FlipY ? H - 1 - v : v (W x H the child's size).
template <class ViewT, bool Swap, bool FlipX, bool FlipY>
class DihedralView : public ImageViewBase<DihedralView<ViewT, Swap, FlipX, FlipY>> {
public:
  using result_type = detail::view_result_t<ViewT>;
  using pixel_type = typename ViewT::pixel_type;
  using prerasterize_type = DihedralView<prerasterize_t<ViewT>, Swap, FlipX, FlipY>;
  static constexpr bool kWritable = detail::IsWritableResult_v<ViewT>;

  explicit DihedralView(ViewT child)
      : m_child(std::move(child)), m_src_cols(m_child.cols()), m_src_rows(m_child.rows()) {}
  /// A child that stands for one of src_cols x src_rows (a prerasterized one).
  DihedralView(ViewT child, int32 src_cols, int32 src_rows)
      : m_child(std::move(child)), m_src_cols(src_cols), m_src_rows(src_rows) {}
  VW_LAZY_VIEW_ASSIGNMENT(DihedralView)

  int32 cols() const { return Swap ? m_src_rows : m_src_cols; }
  int32 rows() const { return Swap ? m_src_cols : m_src_rows; }
  int32 planes() const { return m_child.planes(); }

  int32 source_x(int32 x, int32 y) const {
    int32 const u = Swap ? y : x;
    return FlipX ? m_src_cols - 1 - u : u;
  }
  int32 source_y(int32 x, int32 y) const {
    int32 const v = Swap ? x : y;
    return FlipY ? m_src_rows - 1 - v : v;
  }
  result_type operator()(int32 x, int32 y, int32 p = 0) const {
    return m_child(source_x(x, y), source_y(x, y), p);
  }

  template <class ChildRow> struct MirroredRow {
    ChildRow child;
    int32 last;  // W - 1
    decltype(auto) operator[](int32 x) const { return child[last - x]; }
  };
  /// Without Swap a row is a child row (mirrored under FlipX); with Swap it is a child column.
  auto row(int32 y, int32 p = 0) const {
    if constexpr (Swap) {
      return ProceduralRow<DihedralView>(*this, y, p);
    } else {
      auto r = m_child.row(FlipY ? m_src_rows - 1 - y : y, p);
      if constexpr (FlipX) return MirroredRow<decltype(r)>{r, m_src_cols - 1};
      else return r;
    }
  }

  /// The child region that the output region `out` reads.
  BBox2i source_bbox(BBox2i const& out) const {
    if (out.empty()) return BBox2i();
    int32 u0 = out.min().x(), u1 = out.max().x(), v0 = out.min().y(), v1 = out.max().y();
    if constexpr (Swap) {
      std::swap(u0, v0);
      std::swap(u1, v1);
    }
    if constexpr (FlipX) u0 = m_src_cols - std::exchange(u1, m_src_cols - u0);  // [W-u1, W-u0)
    if constexpr (FlipY) v0 = m_src_rows - std::exchange(v1, m_src_rows - v0);  // [H-v1, H-v0)
    return detail::box_from_ranges(u0, u1, v0, v1);
  }
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    return prerasterize_type(m_child.prerasterize(source_bbox(bbox)), m_src_cols, m_src_rows);
  }

  /// Reads its child at other positions than the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_child, dest)); }
  ViewT const& child() const { return m_child; }

private:
  ViewT m_child;
  int32 m_src_cols, m_src_rows;
};

template <class V> using TransposeView = DihedralView<V, true, false, false>;
template <class V> using FlipHorizontalView = DihedralView<V, false, true, false>;
template <class V> using FlipVerticalView = DihedralView<V, false, false, true>;
template <class V> using Rotate180View = DihedralView<V, false, true, true>;
/// out(x, y) = child(y, H - 1 - x): the top-left output pixel is the child's bottom-left.
template <class V> using Rotate90CWView = DihedralView<V, true, false, true>;
/// out(x, y) = child(W - 1 - y, x): the top-left output pixel is the child's top-right.
template <class V> using Rotate90CCWView = DihedralView<V, true, true, false>;

// ---- Crop ------------------------------------------------------------------------------

/// out(x, y) = child(x + x0, y + y0) for a cols x rows window at (x0, y0).
template <class ViewT> class CropView : public ImageViewBase<CropView<ViewT>> {
public:
  using result_type = detail::view_result_t<ViewT>;
  using pixel_type = typename ViewT::pixel_type;
  using prerasterize_type = CropView<prerasterize_t<ViewT>>;
  static constexpr bool kWritable = detail::IsWritableResult_v<ViewT>;

  CropView(ViewT child, int32 x0, int32 y0, int32 cols, int32 rows)
      : m_child(std::move(child)), m_x0(x0), m_y0(y0), m_cols(cols), m_rows(rows) {
    if (cols < 0 || rows < 0)
      vw_throw(ArgumentErr() << "crop: negative size " << cols << "x" << rows);
  }
  /// The window `bbox` of the child (chapter 14's CropView<ImageView<P>>(image, bbox)); an
  /// empty bbox gives an empty view.
  CropView(ViewT child, BBox2i const& bbox)
      : CropView(std::move(child), bbox.empty() ? 0 : bbox.min().x(), bbox.empty() ? 0 : bbox.min().y(),
                 bbox.empty() ? 0 : bbox.width(), bbox.empty() ? 0 : bbox.height()) {}
  VW_LAZY_VIEW_ASSIGNMENT(CropView)

  int32 cols() const { return m_cols; }
  int32 rows() const { return m_rows; }
  int32 planes() const { return m_child.planes(); }
  result_type operator()(int32 x, int32 y, int32 p = 0) const {
    return m_child(x + m_x0, y + m_y0, p);
  }

  template <class ChildRow> struct ShiftedRow {
    ChildRow child;
    int32 dx;
    decltype(auto) operator[](int32 x) const { return child[x + dx]; }
  };
  auto row(int32 y, int32 p = 0) const {
    auto r = m_child.row(y + m_y0, p);
    return ShiftedRow<decltype(r)>{r, m_x0};
  }

  BBox2i source_bbox(BBox2i const& out) const {
    if (out.empty()) return BBox2i();
    return BBox2i(out.min().x() + m_x0, out.min().y() + m_y0, out.width(), out.height());
  }
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    return prerasterize_type(m_child.prerasterize(source_bbox(bbox)), m_x0, m_y0, m_cols, m_rows);
  }

  /// Reads its child at other positions than the pixel it computes (Aliasing.h); a region of
  /// the crop reads the child's region under it only.
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_memory(dest, BBox2i(0, 0, m_cols, m_rows)); }
  MemoryReads reads_memory(MemoryLayout const& dest, BBox2i const& region) const {
    return reads_elsewhere_over(m_child, dest, source_bbox(region));
  }
  ViewT const& child() const { return m_child; }
  BBox2i window() const { return BBox2i(m_x0, m_y0, m_cols, m_rows); }

private:
  ViewT m_child;
  int32 m_x0, m_y0, m_cols, m_rows;
};

// ---- Subsample -------------------------------------------------------------------------

/// out(x, y) = child(x * xfac, y * yfac); the size is ceil(W / xfac) x ceil(H / yfac).
template <class ViewT> class SubsampleView : public ImageViewBase<SubsampleView<ViewT>> {
public:
  using result_type = detail::view_result_t<ViewT>;
  using pixel_type = typename ViewT::pixel_type;
  using prerasterize_type = SubsampleView<prerasterize_t<ViewT>>;
  static constexpr bool kWritable = detail::IsWritableResult_v<ViewT>;

  SubsampleView(ViewT child, int32 xfac, int32 yfac)
      : SubsampleView(std::move(child), xfac, yfac, 0, 0) {
    m_cols = (m_child.cols() + xfac - 1) / xfac;
    m_rows = (m_child.rows() + yfac - 1) / yfac;
  }
  SubsampleView(ViewT child, int32 xfac, int32 yfac, int32 cols, int32 rows)
      : m_child(std::move(child)), m_xfac(xfac), m_yfac(yfac), m_cols(cols), m_rows(rows) {
    if (xfac < 1 || yfac < 1)
      vw_throw(ArgumentErr() << "subsample: factors must be at least 1, not " << xfac << " and "
                             << yfac);
  }
  VW_LAZY_VIEW_ASSIGNMENT(SubsampleView)

  int32 cols() const { return m_cols; }
  int32 rows() const { return m_rows; }
  int32 planes() const { return m_child.planes(); }
  result_type operator()(int32 x, int32 y, int32 p = 0) const {
    return m_child(x * m_xfac, y * m_yfac, p);
  }

  template <class ChildRow> struct StepRow {
    ChildRow child;
    int32 step;
    decltype(auto) operator[](int32 x) const { return child[x * step]; }
  };
  auto row(int32 y, int32 p = 0) const {
    auto r = m_child.row(y * m_yfac, p);
    return StepRow<decltype(r)>{r, m_xfac};
  }

  /// From the first to the last sampled pixel of the output region, inclusive.
  BBox2i source_bbox(BBox2i const& out) const {
    if (out.empty()) return BBox2i();
    return detail::box_from_ranges(out.min().x() * m_xfac, (out.max().x() - 1) * m_xfac + 1,
                                   out.min().y() * m_yfac, (out.max().y() - 1) * m_yfac + 1);
  }
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    return prerasterize_type(m_child.prerasterize(source_bbox(bbox)), m_xfac, m_yfac, m_cols,
                             m_rows);
  }

  /// Reads its child at other positions than the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_child, dest)); }
  ViewT const& child() const { return m_child; }

private:
  ViewT m_child;
  int32 m_xfac, m_yfac, m_cols, m_rows;
};

// ---- Planes and channels ---------------------------------------------------------------

/// Plane `plane` of the child, as a one-plane view.
template <class ViewT> class SelectPlaneView : public ImageViewBase<SelectPlaneView<ViewT>> {
public:
  using result_type = detail::view_result_t<ViewT>;
  using pixel_type = typename ViewT::pixel_type;
  using prerasterize_type = SelectPlaneView<prerasterize_t<ViewT>>;
  static constexpr bool kWritable = detail::IsWritableResult_v<ViewT>;

  SelectPlaneView(ViewT child, int32 plane) : m_child(std::move(child)), m_plane(plane) {}
  VW_LAZY_VIEW_ASSIGNMENT(SelectPlaneView)

  int32 cols() const { return m_child.cols(); }
  int32 rows() const { return m_child.rows(); }
  int32 planes() const { return 1; }
  result_type operator()(int32 x, int32 y, int32 p = 0) const { return m_child(x, y, m_plane + p); }
  auto row(int32 y, int32 p = 0) const { return m_child.row(y, m_plane + p); }

  BBox2i source_bbox(BBox2i const& out) const { return out; }
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    return prerasterize_type(m_child.prerasterize(source_bbox(bbox)), m_plane);
  }

  /// Reads its child at other positions than the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_child, dest)); }
  ViewT const& child() const { return m_child; }

private:
  ViewT m_child;
  int32 m_plane;
};

namespace detail {
/// The channel type of V's pixels, and what reading one channel of a V pixel gives: a
/// reference when V's pixels are writable references, else a value.
template <class V> struct ChannelAccess {
  using channel_type = std::remove_const_t<PixelChannelType_t<std::remove_cvref_t<typename V::pixel_type>>>;
  using result_type = std::conditional_t<IsWritableResult_v<V>, channel_type&, channel_type>;
};
} // namespace detail

/// Channel `channel` of every pixel of the child, as a view of the channel type.
template <class ViewT> class SelectChannelView : public ImageViewBase<SelectChannelView<ViewT>> {
public:
  using pixel_type = typename detail::ChannelAccess<ViewT>::channel_type;
  using result_type = typename detail::ChannelAccess<ViewT>::result_type;
  using prerasterize_type = SelectChannelView<prerasterize_t<ViewT>>;
  static constexpr bool kWritable = detail::IsWritableResult_v<ViewT>;

  SelectChannelView(ViewT child, int32 channel) : m_child(std::move(child)), m_channel(channel) {}
  VW_LAZY_VIEW_ASSIGNMENT(SelectChannelView)

  int32 cols() const { return m_child.cols(); }
  int32 rows() const { return m_child.rows(); }
  int32 planes() const { return m_child.planes(); }
  result_type operator()(int32 x, int32 y, int32 p = 0) const {
    return compound_select_channel<result_type>(m_child(x, y, p), std::size_t(m_channel));
  }

  template <class ChildRow> struct ChannelRow {
    ChildRow child;
    std::size_t channel;
    result_type operator[](int32 x) const {
      return compound_select_channel<result_type>(child[x], channel);
    }
  };
  auto row(int32 y, int32 p = 0) const {
    auto r = m_child.row(y, p);
    return ChannelRow<decltype(r)>{r, std::size_t(m_channel)};
  }

  BBox2i source_bbox(BBox2i const& out) const { return out; }
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    return prerasterize_type(m_child.prerasterize(source_bbox(bbox)), m_channel);
  }

  /// Reads its child at other positions than the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_child, dest)); }
  ViewT const& child() const { return m_child; }

private:
  ViewT m_child;
  int32 m_channel;
};

/// The child's N channels as planes: plane p * N + c is channel c of plane p.
template <class ViewT> class ChannelsToPlanesView : public ImageViewBase<ChannelsToPlanesView<ViewT>> {
  static constexpr int32 N = int32(PixelNumChannels_v<std::remove_cvref_t<typename ViewT::pixel_type>>);

public:
  using pixel_type = typename detail::ChannelAccess<ViewT>::channel_type;
  using result_type = typename detail::ChannelAccess<ViewT>::result_type;
  using prerasterize_type = ChannelsToPlanesView<prerasterize_t<ViewT>>;
  static constexpr bool kWritable = detail::IsWritableResult_v<ViewT>;

  explicit ChannelsToPlanesView(ViewT child) : m_child(std::move(child)) {}
  VW_LAZY_VIEW_ASSIGNMENT(ChannelsToPlanesView)

  int32 cols() const { return m_child.cols(); }
  int32 rows() const { return m_child.rows(); }
  int32 planes() const { return m_child.planes() * N; }
  result_type operator()(int32 x, int32 y, int32 p = 0) const {
    return compound_select_channel<result_type>(m_child(x, y, p / N), std::size_t(p % N));
  }
  auto row(int32 y, int32 p = 0) const {
    auto r = m_child.row(y, p / N);
    return typename SelectChannelView<ViewT>::template ChannelRow<decltype(r)>{r, std::size_t(p % N)};
  }

  BBox2i source_bbox(BBox2i const& out) const { return out; }
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    return prerasterize_type(m_child.prerasterize(source_bbox(bbox)));
  }

  /// Reads its child at other positions than the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_child, dest)); }
  ViewT const& child() const { return m_child; }

private:
  ViewT m_child;
};

/// The child's N planes (of one-channel pixels) as the N channels of PixelT; read-only, one
/// plane. The child must have exactly N planes.
template <class ViewT, class PixelT>
class PlanesToChannelsView : public ImageViewBase<PlanesToChannelsView<ViewT, PixelT>> {
  static constexpr std::size_t N = PixelNumChannels_v<PixelT>;
  using channel_type = PixelChannelType_t<PixelT>;
  static_assert(PixelNumChannels_v<std::remove_cvref_t<typename ViewT::pixel_type>> == 1,
                "planes_to_channels: the planes must hold one-channel pixels");

public:
  using pixel_type = PixelT;
  using result_type = PixelT;
  using prerasterize_type = PlanesToChannelsView<prerasterize_t<ViewT>, PixelT>;

  explicit PlanesToChannelsView(ViewT child) : m_child(std::move(child)) {
    if (m_child.planes() != int32(N))
      vw_throw(ArgumentErr() << "planes_to_channels: a pixel type of " << N
                             << " channels needs an image of " << N << " planes, not "
                             << m_child.planes());
  }

  int32 cols() const { return m_child.cols(); }
  int32 rows() const { return m_child.rows(); }
  int32 planes() const { return 1; }
  result_type operator()(int32 x, int32 y, int32 = 0) const {
    PixelT result{};
    for (std::size_t c = 0; c < N; ++c)
      compound_select_channel<channel_type&>(result, c) =
          static_cast<channel_type>(compound_select_channel<channel_type>(m_child(x, y, int32(c)), 0));
    return result;
  }

  template <class ChildRow> struct Row {
    std::array<ChildRow, N> planes;
    result_type operator[](int32 x) const {
      PixelT result{};
      for (std::size_t c = 0; c < N; ++c)
        compound_select_channel<channel_type&>(result, c) =
            static_cast<channel_type>(compound_select_channel<channel_type>(planes[c][x], 0));
      return result;
    }
  };
  auto row(int32 y, int32 = 0) const {
    using R = decltype(m_child.row(y, 0));
    return [&]<std::size_t... I>(std::index_sequence<I...>) {
      return Row<R>{{m_child.row(y, int32(I))...}};
    }(std::make_index_sequence<N>());
  }

  BBox2i source_bbox(BBox2i const& out) const { return out; }
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    return prerasterize_type(m_child.prerasterize(source_bbox(bbox)));
  }

  /// Reads its child at other positions than the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_child, dest)); }
  ViewT const& child() const { return m_child; }

private:
  ViewT m_child;
};

#undef VW_LAZY_VIEW_ASSIGNMENT

} // namespace vw

#endif // VW_IMAGE_MANIPULATION_VIEWS_H
