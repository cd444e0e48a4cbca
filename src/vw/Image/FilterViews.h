// The lazy views behind <vw/Image/Filter.h>: linear filters with kernels in correlation form
// over an edge-extended child. The functions of Filter.h build them (and flip convolution
// kernels into this form); use those.
//
//   SeparableFilterView<V, Edge>   out(x, y) = sum_j sum_k wy[j] wx[k] in(x + k - ox, y + j - oy)
//   FilterView2D<V, Edge>          out(x, y) = sum over taps (i, j) of w(i, j) in(x + i - ox, y + j - oy)
//
// where in is the child extended by Edge. Pixels are computed in floating point (float, or
// double for double channels) and the views' pixel type is the child's with that channel
// type (FilterPixel_t). prerasterize(bbox) reads the child region the padded bbox maps to
// ONCE (the child's memory itself when it is an image of that pixel type), then runs row loops
// that vectorize: the y extension is a table of row pointers, the x extension applies only to
// the few columns whose taps leave the image. The separable view runs the vertical pass first
// (into one row of scratch, over the source columns) then the horizontal pass, so each tile
// costs what its own rows cost, however tall the kernel. Rasterized into memory of their
// pixel type (an ImageView, a window of one), the row loops write the destination's rows
// directly (PrefersDirectRasterize), not a tile buffer that would then be copied.
#ifndef VW_IMAGE_FILTERVIEWS_H
#define VW_IMAGE_FILTERVIEWS_H

#include <vw/Core/Exception.h>
#include <vw/Core/ScratchArena.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/EdgeExtension.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/PixelTypeInfo.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/RowKernels.h>

#include <algorithm>
#include <cstddef>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace vw {

namespace detail {

/// The floating type filters compute in for a channel type.
template <class Ch> using FilterFloat_t = std::conditional_t<std::is_same_v<Ch, double>, double, float>;
/// The pixel type of a filter of pixels P: P with floating channels.
template <class P> using FilterPixel_t = PixelChannelCast_t<P, FilterFloat_t<PixelChannelType_t<P>>>;

/// A 1-D kernel in correlation form: out(x) = sum_k w[k] in(x + k - origin).
template <class F> struct Kernel1D {
  std::shared_ptr<std::vector<F> const> weights;
  int32 origin = 0;
  int symmetry = 0;  ///< +1: w[k] == w[n-1-k]; -1: w[k] == -w[n-1-k]; 0: neither

  Kernel1D() = default;
  Kernel1D(std::vector<double> const& w, int32 o) : origin(o) {
    if (w.empty()) vw_throw(ArgumentErr() << "filter: empty kernel");
    if (o < 0 || o >= int32(w.size()))
      vw_throw(ArgumentErr() << "filter: kernel origin " << o << " outside a kernel of size " << w.size());
    std::vector<F> v(w.begin(), w.end());
    bool sym = true, anti = true;
    for (std::size_t k = 0; k < v.size(); ++k) {
      sym = sym && v[k] == v[v.size() - 1 - k];
      anti = anti && v[k] == -v[v.size() - 1 - k];
    }
    symmetry = sym ? 1 : anti ? -1 : 0;
    weights = std::make_shared<std::vector<F> const>(std::move(v));
  }
  int32 size() const { return int32(weights->size()); }
  int32 after() const { return size() - 1 - origin; }  ///< taps right of (below) the origin
  F const* data() const { return weights->data(); }
};

/// A 2-D kernel in correlation form, kept as its nonzero taps.
template <class F> struct Kernel2D {
  struct Tap { int32 dx, dy; };  // offsets from the output pixel
  std::shared_ptr<std::vector<Tap> const> taps;
  std::shared_ptr<std::vector<F> const> weights;
  int32 left = 0, right = 0, top = 0, bottom = 0;  // reach of the kernel

  Kernel2D() = default;
  /// w is cols x rows, row-major; (ox, oy) the tap reading the output pixel itself.
  Kernel2D(std::vector<double> const& w, int32 cols, int32 rows, int32 ox, int32 oy) {
    if (cols <= 0 || rows <= 0) vw_throw(ArgumentErr() << "filter: empty kernel");
    if (ox < 0 || ox >= cols || oy < 0 || oy >= rows)
      vw_throw(ArgumentErr() << "filter: kernel origin (" << ox << ", " << oy << ") outside a "
                             << cols << "x" << rows << " kernel");
    left = ox, right = cols - 1 - ox, top = oy, bottom = rows - 1 - oy;
    std::vector<Tap> t;
    std::vector<F> v;
    for (int32 j = 0; j < rows; ++j)
      for (int32 i = 0; i < cols; ++i)
        if (F const c = F(w[std::size_t(j) * cols + i]); c != F(0)) {
          t.push_back({i - ox, j - oy});
          v.push_back(c);
        }
    // Two output rows y and y + 1 read rows[0 .. rows]; input row r feeds row y with the
    // kernel's row r and row y + 1 with its row r - 1. In r-major order each output row sees
    // its taps in the same order as the one-row loop, so both give identical sums.
    std::vector<Pair> pr;
    for (int32 r = 0; r <= rows; ++r)
      for (int32 i = 0; i < cols; ++i) {
        F const c0 = r < rows ? F(w[std::size_t(r) * cols + i]) : F(0);
        F const c1 = r > 0 ? F(w[std::size_t(r - 1) * cols + i]) : F(0);
        if (c0 != F(0) || c1 != F(0)) pr.push_back({r, i - ox, c0, c1});
      }
    taps = std::make_shared<std::vector<Tap> const>(std::move(t));
    weights = std::make_shared<std::vector<F> const>(std::move(v));
    pairs = std::make_shared<std::vector<Pair> const>(std::move(pr));
  }
  int32 size() const { return int32(weights->size()); }

  using Pair = FilterPair<F>;  // w0 for the first output row, w1 for the second
  std::shared_ptr<std::vector<Pair> const> pairs;
};

/// [lo, hi) of the indices of a row of n that indices [a, b) read under EdgeT (empty when
/// they all read zero).
template <class EdgeT> std::pair<int32, int32> filter_source_range(int32 a, int32 b, int32 n) {
  if constexpr (std::is_same_v<EdgeT, NoEdgeExtension>) return {a, b};
  if (a >= 0 && b <= n) return {a, b};
  if constexpr (std::is_same_v<EdgeT, ConstantEdgeExtension>) {
    return {std::clamp(a, 0, n - 1), std::clamp(b - 1, 0, n - 1) + 1};
  } else if constexpr (std::is_same_v<EdgeT, ZeroEdgeExtension>) {
    int32 const lo = std::max(a, 0), hi = std::min(b, n);
    return lo < hi ? std::pair{lo, hi} : std::pair{0, 0};
  } else {
    if (int64(b) - a >= 2 * int64(n)) return {0, n};
    int32 lo = n, hi = 0;
    for (int32 i = a; i < b; ++i)
      if (int32 const m = EdgeT::map(i, n); m >= 0) lo = std::min(lo, m), hi = std::max(hi, m + 1);
    return lo < hi ? std::pair{lo, hi} : std::pair{0, 0};
  }
}

// The row loops themselves (weighted_sum, weighted_sum2) are the library's dispatched kernels
// of RowKernels.h, for float and double: no SIMD code here, nothing depends on -m flags.

/// The child pixels over a source box, as raw channel rows of FP: the child's own memory
/// when its prerasterized form has raw rows of FP (HasRawRows, ViewTraits.h) or is a strided
/// view of FP with unit column stride, else a copy.
template <class ViewT, class FP> class FilterSource {
  using PT = prerasterize_t<ViewT>;
  static constexpr bool kRawRows =
      HasRawRows_v<PT> && std::is_same_v<std::remove_cvref_t<decltype(std::declval<PT const&>()(0, 0, 0))>, FP>;

public:
  using F = PixelChannelType_t<FP>;
  static constexpr std::ptrdiff_t N = PixelNumChannels_v<FP>;

  FilterSource(ViewT const& view, BBox2i const& box) : m_pre(view.prerasterize(box)), m_box(box) {
    int32 const x = box.min().x(), y = box.min().y();
    if constexpr (kRawRows) {
      return;  // row() addresses m_pre's rows
    } else if constexpr (std::is_same_v<PT, StridedView<FP>> || std::is_same_v<PT, StridedView<FP const>>) {
      if (m_pre.cstride() == 1) {
        m_base = reinterpret_cast<F const*>(&m_pre(x, y, 0));
        m_rstride = m_pre.rstride() * N;
        m_pstride = m_pre.pstride() * N;
        return;
      }
    }
    copy_child();
  }

  /// Channel row y (source coordinates) of plane p, starting at column box.min().x().
  F const* row(int32 y, int32 p) const {
    if constexpr (kRawRows) return reinterpret_cast<F const*>(&m_pre(m_box.min().x(), y, p));
    else return m_base + p * m_pstride + (y - m_box.min().y()) * m_rstride;
  }

private:
  void copy_child() {
    m_copy = scratch_image<FP>(m_box.width(), m_box.height(), m_pre.planes());
    vw::rasterize(m_pre, m_copy, m_box);
    m_base = reinterpret_cast<F const*>(m_copy.data());
    m_rstride = m_copy.rstride() * N;
    m_pstride = m_copy.pstride() * N;
  }

  prerasterize_t<ViewT> m_pre;
  BBox2i m_box;
  ImageView<FP> m_copy;
  F const* m_base = nullptr;
  std::ptrdiff_t m_rstride = 0, m_pstride = 0;
};

/// Shared parts of the two filter views.
template <class ViewT, class EdgeT> class FilterViewCommon {
public:
  using pixel_type = FilterPixel_t<typename ViewT::pixel_type>;
  using F = PixelChannelType_t<pixel_type>;
  static constexpr int32 N = int32(PixelNumChannels_v<pixel_type>);
  static_assert(sizeof(pixel_type) == N * sizeof(F) && std::is_trivially_copyable_v<pixel_type>,
                "filters need pixels made of their channels only");

  explicit FilterViewCommon(ViewT child) : m_child(std::move(child)) {}
  int32 cols() const { return m_child.cols(); }
  int32 rows() const { return m_child.rows(); }
  int32 planes() const { return m_child.planes(); }
  /// Reads its child at other positions than the pixel it computes (Aliasing.h); the views
  /// answer per region too, through their source_bbox.
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_child, dest)); }
  ViewT const& child() const { return m_child; }
  /// The child's tile hint at run time (an ImageViewRef child gives its held view's).
  TileHint runtime_tile_hint() const { return tile_hint_of(m_child); }

protected:
  /// The child pixels that output region `out` reads through a kernel reaching `left`,
  /// `right`, `top` and `bottom` pixels from its origin, edge extension folded in (empty
  /// when they all read zero, or the child has no pixels).
  BBox2i kernel_source_bbox(BBox2i const& out, int32 left, int32 right, int32 top, int32 bottom) const {
    int32 const W = m_child.cols(), H = m_child.rows();
    if (out.empty() || W == 0 || H == 0) return BBox2i();
    auto const [sx0, sx1] = filter_source_range<EdgeT>(out.min().x() - left, out.max().x() + right, W);
    auto const [sy0, sy1] = filter_source_range<EdgeT>(out.min().y() - top, out.max().y() + bottom, H);
    if (sx0 >= sx1 || sy0 >= sy1) return BBox2i();
    return BBox2i(sx0, sy0, sx1 - sx0, sy1 - sy0);
  }

  /// The child pixel (x, y) extended by EdgeT, as channels; false when it reads zero.
  bool extended_pixel(int32 x, int32 y, int32 p, pixel_type& out) const {
    int32 const W = m_child.cols(), H = m_child.rows();
    if (W == 0 || H == 0) return false;
    int32 const mx = EdgeT::map(x, W), my = EdgeT::map(y, H);
    if (mx < 0 || my < 0) return false;
    out = convert_pixel_for_assignment<pixel_type>(m_child(mx, my, p));
    return true;
  }
  static F* channel_data(pixel_type& p) { return reinterpret_cast<F*>(&p); }

  /// Where the row loops write a bbox region: channel row j (of the region) of plane p starts
  /// at base + j rs + p ps, its pixels contiguous. A tile buffer, or the destination itself.
  struct OutRows {
    F* base;
    std::ptrdiff_t rs, ps;
    F* row(int32 j, int32 p) const { return base + j * rs + p * ps; }
  };
  template <class P> static OutRows rows_of(P* data, std::ptrdiff_t rstride, std::ptrdiff_t pstride) {
    return {reinterpret_cast<F*>(data), rstride * N, pstride * N};
  }

  /// Whether there is anything to compute over bbox into out (zeros written where not): a
  /// child with no pixels gives zeros under zero extension and is an error under the others.
  bool start(BBox2i const& bbox, OutRows const& out) const {
    if (bbox.empty() || planes() == 0) return false;
    if (m_child.cols() == 0 || m_child.rows() == 0) {
      if (!std::is_same_v<EdgeT, ZeroEdgeExtension>)
        vw_throw(ArgumentErr() << "filter: an empty image has no edge to extend");
      fill_zero(bbox, out);
      return false;
    }
    return true;
  }
  void fill_zero(BBox2i const& bbox, OutRows const& out) const {
    for (int32 p = 0; p < planes(); ++p)
      for (int32 j = 0; j < bbox.height(); ++j) std::fill_n(out.row(j, p), std::ptrdiff_t(bbox.width()) * N, F(0));
  }

  /// prerasterize and rasterize of a view Self whose compute(OutRows, bbox) writes the bbox
  /// region: into a tile buffer, or straight into a memory destination of the pixel type
  /// (saving the copy out of the buffer; the rasterizer asks for this, PrefersDirectRasterize).
  template <class Self> BufferView<pixel_type> prerasterize_with(Self const& self, BBox2i const& bbox) const {
    ImageView<pixel_type> out = scratch_image<pixel_type>(bbox.width(), bbox.height(), planes());
    if (OutRows const o = rows_of(out.data(), out.rstride(), out.pstride()); start(bbox, o)) self.compute(o, bbox);
    return BufferView<pixel_type>(std::move(out), bbox.min().x(), bbox.min().y(), cols(), rows());
  }
  template <class Self, class DestT> void rasterize_with(Self const& self, DestT const& dest, BBox2i const& bbox) const {
    check_rasterize_sizes(planes(), bbox, dest.cols(), dest.rows(), dest.planes());
    if (auto const d = vw::detail::direct_rows<pixel_type>(dest)) {
      if (OutRows const o = rows_of(d->data, d->rstride, d->pstride); start(bbox, o)) self.compute(o, bbox);
    } else {
      vw::rasterize(prerasterize_with(self, bbox), dest, bbox);
    }
  }

  /// Row pointers of the source rows y + dy for dy in [-top, bottom] (a zero row where the
  /// extension reads zero), into ptrs.
  template <class Source>
  void source_rows(Source const& src, int32 y, int32 top, int32 bottom, int32 p, F const* zero,
                   F const** ptrs) const {
    int32 const H = m_child.rows();
    for (int32 d = -top; d <= bottom; ++d) {
      int32 const m = EdgeT::map(y + d, H);
      ptrs[d + top] = m < 0 ? zero : src.row(m, p);
    }
  }

  ViewT m_child;
};

} // namespace detail

/// Separable linear filter of its child (see the header comment).
template <class ViewT, EdgeExtensionMode EdgeT>
class SeparableFilterView : public ImageViewBase<SeparableFilterView<ViewT, EdgeT>>,
                            public detail::FilterViewCommon<ViewT, EdgeT> {
  using Common = detail::FilterViewCommon<ViewT, EdgeT>;
  using typename Common::F;
  using Common::N;

public:
  using pixel_type = typename Common::pixel_type;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;
  using Common::cols;
  using Common::planes;
  using Common::rows;

  SeparableFilterView(ViewT child, detail::Kernel1D<F> kx, detail::Kernel1D<F> ky)
      : Common(std::move(child)), m_kx(std::move(kx)), m_ky(std::move(ky)) {}

  pixel_type operator()(int32 x, int32 y, int32 p = 0) const {
    F acc[N] = {};
    pixel_type v;
    for (int32 j = 0; j < m_ky.size(); ++j)
      for (int32 k = 0; k < m_kx.size(); ++k)
        if (this->extended_pixel(x + k - m_kx.origin, y + j - m_ky.origin, p, v))
          for (int32 c = 0; c < N; ++c) acc[c] += m_ky.data()[j] * (m_kx.data()[k] * Common::channel_data(v)[c]);
    pixel_type out;
    for (int32 c = 0; c < N; ++c) Common::channel_data(out)[c] = acc[c];
    return out;
  }

  prerasterize_type prerasterize(BBox2i const& bbox) const { return this->prerasterize_with(*this, bbox); }
  /// Writes the bbox region into dest: straight into its rows when they are contiguous pixels
  /// of pixel_type (an ImageView, a window of one), else through prerasterize.
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    this->rasterize_with(*this, dest, bbox);
  }

  /// The child region output region `out` reads (ViewTraits.h): the kernels' reach around
  /// it, mapped by the edge extension; empty when it reads only zeros.
  BBox2i source_bbox(BBox2i const& out) const {
    return this->kernel_source_bbox(out, m_kx.origin, m_kx.after(), m_ky.origin, m_ky.after());
  }
  /// How computing region reads dest: as the child over source_bbox(region) (Aliasing.h).
  using Common::reads_memory;
  MemoryReads reads_memory(MemoryLayout const& dest, BBox2i const& region) const {
    return reads_elsewhere_over(this->m_child, dest, source_bbox(region));
  }

  detail::Kernel1D<F> const& x_kernel() const { return m_kx; }
  detail::Kernel1D<F> const& y_kernel() const { return m_ky; }

private:
  friend Common;
  void compute(typename Common::OutRows const& out, BBox2i const& bbox) const {
    int32 const W = this->m_child.cols();
    int32 const x0 = bbox.min().x(), x1 = bbox.max().x(), y0 = bbox.min().y();
    int32 const nx = m_kx.size(), ny = m_ky.size(), ox = m_kx.origin;
    BBox2i const need = source_bbox(bbox);
    if (need.empty()) {  // everything reads zero
      this->fill_zero(bbox, out);
      return;
    }
    int32 const sx0 = need.min().x(), sx1 = need.max().x();
    detail::FilterSource<ViewT, pixel_type> const src(this->m_child, need);
    std::ptrdiff_t const sw = std::ptrdiff_t(sx1 - sx0) * N;
    // Scratch rows from the thread's arena (Core/ScratchArena.h): the vertical pass's result
    // and a row of zeros.
    ScratchArray<F> const line{std::size_t(sw)}, zero{std::size_t(sw)};
    std::fill(zero.begin(), zero.end(), F(0));
    std::vector<F const*> rows(static_cast<std::size_t>(ny)), taps(static_cast<std::size_t>(nx));
    // Output columns [ix0, ix1) have all their taps inside the image.
    int32 const ix0 = std::clamp(ox, x0, x1), ix1 = std::clamp(W - m_kx.after(), ix0, x1);
    if (ix0 < ix1)
      for (int32 k = 0; k < nx; ++k) taps[k] = line.data() + std::ptrdiff_t(ix0 + k - ox - sx0) * N;
    for (int32 p = 0; p < planes(); ++p)
      for (int32 j = 0; j < bbox.height(); ++j) {
        this->source_rows(src, y0 + j, m_ky.origin, m_ky.after(), p, zero.data(), rows.data());
        detail::weighted_sum(line.data(), rows.data(), m_ky.data(), ny, m_ky.symmetry, sw);
        F* o = out.row(j, p);
        detail::weighted_sum(o + std::ptrdiff_t(ix0 - x0) * N, taps.data(), m_kx.data(), nx,
                             m_kx.symmetry, std::ptrdiff_t(ix1 - ix0) * N);
        for (int32 x = x0; x < ix0; ++x) border_pixel(o + std::ptrdiff_t(x - x0) * N, line.data(), x, sx0, W);
        for (int32 x = ix1; x < x1; ++x) border_pixel(o + std::ptrdiff_t(x - x0) * N, line.data(), x, sx0, W);
      }
  }

  // A column whose taps leave the image: each tap reads the column the extension maps it to.
  void border_pixel(F* out, F const* line, int32 x, int32 sx0, int32 W) const {
    F acc[N] = {};
    for (int32 k = 0; k < m_kx.size(); ++k) {
      int32 const m = EdgeT::map(x + k - m_kx.origin, W);
      if (m < 0) continue;
      for (int32 c = 0; c < N; ++c) acc[c] += m_kx.data()[k] * line[std::ptrdiff_t(m - sx0) * N + c];
    }
    for (int32 c = 0; c < N; ++c) out[c] = acc[c];
  }

  detail::Kernel1D<F> m_kx, m_ky;
};

/// General 2-D linear filter of its child (see the header comment).
template <class ViewT, EdgeExtensionMode EdgeT>
class FilterView2D : public ImageViewBase<FilterView2D<ViewT, EdgeT>>,
                     public detail::FilterViewCommon<ViewT, EdgeT> {
  using Common = detail::FilterViewCommon<ViewT, EdgeT>;
  using typename Common::F;
  using Common::N;

public:
  using pixel_type = typename Common::pixel_type;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;
  using Common::cols;
  using Common::planes;
  using Common::rows;

  FilterView2D(ViewT child, detail::Kernel2D<F> kernel) : Common(std::move(child)), m_k(std::move(kernel)) {}

  pixel_type operator()(int32 x, int32 y, int32 p = 0) const {
    F acc[N] = {};
    pixel_type v;
    for (int32 t = 0; t < m_k.size(); ++t) {
      auto const tap = (*m_k.taps)[t];
      if (this->extended_pixel(x + tap.dx, y + tap.dy, p, v))
        for (int32 c = 0; c < N; ++c) acc[c] += (*m_k.weights)[t] * Common::channel_data(v)[c];
    }
    pixel_type out;
    for (int32 c = 0; c < N; ++c) Common::channel_data(out)[c] = acc[c];
    return out;
  }

  prerasterize_type prerasterize(BBox2i const& bbox) const { return this->prerasterize_with(*this, bbox); }
  /// Writes the bbox region into dest: straight into its rows when they are contiguous pixels
  /// of pixel_type (an ImageView, a window of one), else through prerasterize.
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    this->rasterize_with(*this, dest, bbox);
  }

  /// The child region output region `out` reads (ViewTraits.h): the kernel's reach around
  /// it (its full extent, zero taps included), mapped by the edge extension.
  BBox2i source_bbox(BBox2i const& out) const {
    return this->kernel_source_bbox(out, m_k.left, m_k.right, m_k.top, m_k.bottom);
  }
  /// How computing region reads dest: as the child over source_bbox(region) (Aliasing.h).
  using Common::reads_memory;
  MemoryReads reads_memory(MemoryLayout const& dest, BBox2i const& region) const {
    return reads_elsewhere_over(this->m_child, dest, source_bbox(region));
  }

private:
  friend Common;
  void compute(typename Common::OutRows const& out, BBox2i const& bbox) const {
    int32 const W = this->m_child.cols();
    int32 const x0 = bbox.min().x(), x1 = bbox.max().x(), y0 = bbox.min().y();
    BBox2i const need = source_bbox(bbox);
    int32 const n = m_k.size();
    if (need.empty() || n == 0) {
      this->fill_zero(bbox, out);
      return;
    }
    int32 const sx0 = need.min().x(), sx1 = need.max().x();
    detail::FilterSource<ViewT, pixel_type> const src(this->m_child, need);
    ScratchArray<F> const zero(std::size_t(sx1 - sx0) * N);  // a row of zeros (Core/ScratchArena.h)
    std::fill(zero.begin(), zero.end(), F(0));
    int32 const kh = m_k.top + m_k.bottom + 1;
    std::vector<F const*> rows(static_cast<std::size_t>(kh + 1)), taps(static_cast<std::size_t>(n));
    auto const& pairs = *m_k.pairs;
    std::vector<F const*> pair_ptrs(pairs.size());
    int32 const kw = m_k.left + m_k.right + 1;
    bool const two_rows = kh >= 2 && n == kw * kh;  // dense kernels
    int32 const ix0 = std::clamp(m_k.left, x0, x1), ix1 = std::clamp(W - m_k.right, ix0, x1);
    for (int32 p = 0; p < planes(); ++p)
      for (int32 j = 0; j < bbox.height(); ++j) {
        if (two_rows && j + 1 < bbox.height()) {  // two rows at once
          this->source_rows(src, y0 + j, m_k.top, m_k.bottom + 1, p, zero.data(), rows.data());
          for (std::size_t e = 0; e < pairs.size() && ix0 < ix1; ++e)
            pair_ptrs[e] = rows[pairs[e].r] + std::ptrdiff_t(ix0 + pairs[e].dx - sx0) * N;
          F* o0 = out.row(j, p);
          F* o1 = out.row(j + 1, p);
          std::ptrdiff_t const off = std::ptrdiff_t(ix0 - x0) * N;
          detail::weighted_sum2(o0 + off, o1 + off, pair_ptrs.data(), pairs.data(), kw, kh,
                                std::ptrdiff_t(ix1 - ix0) * N);
          for (F* o : {o0, o1}) {
            F const* const* r = o == o0 ? rows.data() : rows.data() + 1;
            for (int32 x = x0; x < ix0; ++x) border_pixel(o + std::ptrdiff_t(x - x0) * N, r, x, sx0, W);
            for (int32 x = ix1; x < x1; ++x) border_pixel(o + std::ptrdiff_t(x - x0) * N, r, x, sx0, W);
          }
          ++j;
          continue;
        }
        this->source_rows(src, y0 + j, m_k.top, m_k.bottom, p, zero.data(), rows.data());
        for (int32 t = 0; t < n && ix0 < ix1; ++t) {
          auto const tap = (*m_k.taps)[t];
          taps[t] = rows[tap.dy + m_k.top] + std::ptrdiff_t(ix0 + tap.dx - sx0) * N;
        }
        F* o = out.row(j, p);
        detail::weighted_sum(o + std::ptrdiff_t(ix0 - x0) * N, taps.data(), m_k.weights->data(), n, 0,
                             std::ptrdiff_t(ix1 - ix0) * N);
        for (int32 x = x0; x < ix0; ++x) border_pixel(o + std::ptrdiff_t(x - x0) * N, rows.data(), x, sx0, W);
        for (int32 x = ix1; x < x1; ++x) border_pixel(o + std::ptrdiff_t(x - x0) * N, rows.data(), x, sx0, W);
      }
  }

  void border_pixel(F* out, F const* const* rows, int32 x, int32 sx0, int32 W) const {
    F acc[N] = {};
    for (int32 t = 0; t < m_k.size(); ++t) {
      auto const tap = (*m_k.taps)[t];
      int32 const m = EdgeT::map(x + tap.dx, W);
      if (m < 0) continue;
      F const* r = rows[tap.dy + m_k.top] + std::ptrdiff_t(m - sx0) * N;
      for (int32 c = 0; c < N; ++c) acc[c] += (*m_k.weights)[t] * r[c];
    }
    for (int32 c = 0; c < N; ++c) out[c] = acc[c];
  }

  detail::Kernel2D<F> m_k;
};

/// The rasterizer lets the filters write a memory destination's tiles themselves.
template <class ViewT, EdgeExtensionMode EdgeT> struct PrefersDirectRasterize<SeparableFilterView<ViewT, EdgeT>> : std::true_type {};
template <class ViewT, EdgeExtensionMode EdgeT> struct PrefersDirectRasterize<FilterView2D<ViewT, EdgeT>> : std::true_type {};

} // namespace vw

#endif // VW_IMAGE_FILTERVIEWS_H
