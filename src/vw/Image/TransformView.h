// TransformView: an image warped by a transform functor (TransformFunctors.h), lazily. Pixel
// (x, y) of the view is the edge-extended input interpolated at functor.reverse((x, y)).
//
//   auto warped = transform(image, HomographyTransform(H), ZeroEdgeExtension(), BicubicInterpolation());
//   ImageView<float> out = warped;                         // same size as the input
//   ImageView<float> part = crop(warped, -50, -50, 800, 600);   // any window of the plane
//
// The view asks the rasterizer for square tiles (TileHint.h). Rasterizing a tile reverse-maps
// it (reverse_bbox), reads the input over the region that needs (prerasterizing a lazy input
// there once; a region too large to hold, as under a strong zoom-out, is read pixel by pixel
// instead), then runs one loop per row over raw memory: pixels whose
// taps all lie in that memory take the check-free path, the others (near the edges, or
// outside the region) go through the edge extension. Both paths compute the same values, so
// results do not depend on the tiling. Positions that are not finite (w = 0 of a
// homography, a lookup table's "no source") give zero pixels.
#ifndef VW_IMAGE_TRANSFORMVIEW_H
#define VW_IMAGE_TRANSFORMVIEW_H

#include <vw/Core/ScratchArena.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/EdgeExtension.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/Interpolation.h>
#include <vw/Image/RowKernels.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/TileHint.h>
#include <vw/Image/TransformFunctors.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace vw {

/// What transform() needs of a functor (TransformBase supplies reverse_row and reverse_bbox).
template <class T>
concept TransformFunctor = requires(T const& f, int32 i, double* d, BBox2i const& b) {
  f.reverse(Vector2());
  f.reverse_row(i, i, i, d, d);
  { f.reverse_bbox(b) } -> std::convertible_to<BBox2>;
};

namespace detail {

/// Pixels of a region (x0, y0, w, h) of an image, in memory with strides (made from the
/// memory_window of a view that HasStrides).
template <class P> struct SourceWindow {
  P const* ptr = nullptr;  // pixel (x0, y0) of plane 0
  std::ptrdiff_t cs = 1, rs = 0, ps = 0;
  int32 x0 = 0, y0 = 0, w = 0, h = 0;
  SourceWindow() = default;
  /// The pixels of a memory window (detail::memory_window) as the region at (x0, y0).
  template <class M>
  SourceWindow(M const& mem, int32 x0_, int32 y0_)
      : ptr(mem.data()), cs(mem.cstride()), rs(mem.rstride()), ps(mem.pstride()), x0(x0_), y0(y0_),
        w(mem.cols()), h(mem.rows()) {}
  bool contains(int32 x, int32 y) const { return x >= x0 && x < x0 + w && y >= y0 && y < y0 + h; }
  P const& at(int32 x, int32 y, int32 p) const { return ptr[(x - x0) * cs + (y - y0) * rs + p * ps]; }
};

} // namespace detail

template <class ViewT, TransformFunctor TransformT, InterpolationMode InterpT, EdgeExtensionMode EdgeT>
class TransformView : public ImageViewBase<TransformView<ViewT, TransformT, InterpT, EdgeT>> {
public:
  using pixel_type = typename ViewT::pixel_type;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;
  /// A tile's input region grows with its diagonal under a rotation: square tiles read least.
  static constexpr TileHint tile_hint = TileHint::squares;

  /// The warped `child` seen through a cols x rows window at the origin of the output plane.
  TransformView(ViewT child, TransformT func, int32 cols, int32 rows)
      : m_child(std::move(child)), m_func(std::move(func)), m_cols(cols), m_rows(rows) {
    if (cols < 0 || rows < 0) vw_throw(ArgumentErr() << "transform: negative size " << cols << "x" << rows);
    if (!std::is_same_v<EdgeT, ZeroEdgeExtension> && (m_child.cols() == 0 || m_child.rows() == 0))
      vw_throw(ArgumentErr() << "transform: an empty image has no edge to extend");
  }

  int32 cols() const { return m_cols; }
  int32 rows() const { return m_rows; }
  int32 planes() const { return m_child.planes(); }

  /// One pixel (computed like the rasterized ones, reading the input per tap).
  pixel_type operator()(int32 x, int32 y, int32 p = 0) const {
    double sx, sy;
    m_func.reverse_row(x, y, 1, &sx, &sy);
    if (m_child.cols() == 0 || m_child.rows() == 0) return pixel_type{};
    return sample_edge(sx, sy, p, detail::SourceWindow<pixel_type>{});
  }

  /// The pixels of bbox (anywhere in the output plane), computed now.
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    ImageView<pixel_type> buffer = detail::scratch_image<pixel_type>(bbox.width(), bbox.height(), planes());
    render(bbox, Out{buffer.data(), buffer.rstride(), buffer.pstride(), bbox.min().x(), bbox.min().y()});
    return prerasterize_type(std::move(buffer), bbox.min().x(), bbox.min().y(), m_cols, m_rows);
  }
  /// Writes the bbox region into dest: straight into its memory when its pixels are of this
  /// type with unit column stride (an ImageView, a window of one: the rasterizer hands its
  /// tiles so, see PrefersDirectRasterize below), which saves the copy out of a tile buffer
  /// and that buffer's room in the cache; otherwise through prerasterize.
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    detail::check_rasterize_sizes(planes(), bbox, dest.cols(), dest.rows(), dest.planes());
    if (auto const d = detail::direct_rows<pixel_type>(dest))
      render(bbox, Out{d->data, d->rstride, d->pstride, bbox.min().x(), bbox.min().y()});
    else
      vw::rasterize(prerasterize(bbox), dest, bbox);
  }

  /// The input pixels (child coordinates, after edge extension) the pixels of `out` read;
  /// exact for the affine functors, sampled for the others.
  BBox2i source_bbox(BBox2i const& out) const {
    if (out.empty() || m_child.cols() == 0 || m_child.rows() == 0) return BBox2i();
    BBox2 const s = m_func.reverse_bbox(out);
    if (s.empty()) return BBox2i();
    constexpr int32 b = InterpT::pixel_buffer;
    auto cl = [](double v) { return int32(std::clamp(std::floor(v), -1e9, 1e9)); };
    BBox2i const raw(Vector2i(cl(s.min()[0]) - b, cl(s.min()[1]) - b),
                     Vector2i(cl(s.max()[0]) + b + 1, cl(s.max()[1]) + b + 1));
    BBox2i const mapped = EdgeExtensionView<ViewT, EdgeT>(m_child).source_bbox(raw);
    return intersection(mapped, BBox2i(0, 0, m_child.cols(), m_child.rows()));
  }

  /// Reads its child at other positions than the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_child, dest)); }
  ViewT const& child() const { return m_child; }
  TransformT const& functor() const { return m_func; }

private:
  using P = pixel_type;
  using F = detail::InterpolationFloat_t<PixelChannelType_t<P>>;
  using FP = PixelChannelCast_t<P, F>;
  using Window = detail::SourceWindow<P>;
  /// Where render writes: pixel (x, y, p) of the output plane at ptr[(x - ox) + (y - oy) * rs
  /// + p * ps] (unit column stride).
  struct Out {
    P* ptr;
    std::ptrdiff_t rs, ps;
    int32 ox, oy;
    P* at(int32 x, int32 y, int32 p) const { return ptr + (x - ox) + std::ptrdiff_t(y - oy) * rs + p * ps; }
  };
  static constexpr bool kNearest = std::is_same_v<InterpT, NearestPixelInterpolation>;
  static constexpr bool kBicubic = std::is_same_v<InterpT, BicubicInterpolation>;
  static_assert(kNearest || kBicubic || std::is_same_v<InterpT, BilinearInterpolation>,
                "transform: unknown interpolation mode");
  // Taps before / after floor(x) (nearest: the rounded position itself).
  static constexpr int32 kBefore = kBicubic ? 1 : 0;
  static constexpr int32 kAfter = kNearest ? 0 : kBicubic ? 2 : 1;
  /// Largest input region (pixels) a tile materializes; beyond it, reads are per pixel.
  static constexpr std::size_t kMaxSourcePixels = std::size_t(1) << 22;
  /// Columns of the strips a tile is computed in. Under a rotation each output row crosses
  /// rows of the input in proportion to its length; short rows keep the rows the next output
  /// row reads again in the cache (measured, 12 degrees, float: a 256-wide tile 10-15% slower
  /// in one piece than in strips of 64 or 128, and than full-width bands).
  static constexpr int32 kStrip = 128;

  static FP to_float(P const& v) { return FP(pixel_channel_cast<F>(v)); }

  /// Interpolation at (x, y) given a tap reader; tx, ty are the fractions.
  template <class Tap> static P combine(F tx, F ty, Tap const& tap) {
    if constexpr (kNearest) {
      return tap(0, 0);
    } else if constexpr (kBicubic) {
      F wx[4], wy[4];
      BicubicInterpolation::weights(tx, wx);
      BicubicInterpolation::weights(ty, wy);
      return cubic_sum(wx, wy, tap);
    } else {
      FP const top = FP(to_float(tap(0, 0)) * (1 - tx) + to_float(tap(1, 0)) * tx);
      FP const bot = FP(to_float(tap(0, 1)) * (1 - tx) + to_float(tap(1, 1)) * tx);
      return detail::round_pixel<P>(FP(top * (1 - ty) + bot * ty));
    }
  }

  /// The bicubic sum given the weights.
  template <class Tap> static P cubic_sum(F const* wx, F const* wy, Tap const& tap) {
    FP sum{};
    for (int32 j = 0; j < 4; ++j) {
      FP line{};
      for (int32 i = 0; i < 4; ++i) line = FP(line + to_float(tap(i - 1, j - 1)) * wx[i]);
      sum = FP(sum + line * wy[j]);
    }
    return detail::round_pixel<P>(sum);
  }

  /// The general path: each tap through the edge extension, from `win` when it holds it.
  P sample_edge(double x, double y, int32 p, Window const& win) const {
    if (!std::isfinite(x) || !std::isfinite(y)) return P{};
    x = std::clamp(x, -1e9, 1e9);
    y = std::clamp(y, -1e9, 1e9);
    double const fx = kNearest ? std::floor(x + 0.5) : std::floor(x);
    double const fy = kNearest ? std::floor(y + 0.5) : std::floor(y);
    int32 const ix = int32(fx), iy = int32(fy);
    int32 const nc = m_child.cols(), nr = m_child.rows();
    auto tap = [&](int32 i, int32 j) -> P {
      int32 const mx = EdgeT::map(ix + i, nc), my = EdgeT::map(iy + j, nr);
      if (mx < 0 || my < 0 || mx >= nc || my >= nr) return P{};
      if (win.contains(mx, my)) return win.at(mx, my, p);
      return P(m_child(mx, my, p));
    };
    return combine(F(x - fx), F(y - fy), tap);
  }

  /// Bicubic rows of pixels made of channels of a kernel type (RowKernels.h) run in the
  /// library's dispatched kernel; bilinear, nearest and the other types in the per-pixel loop
  /// below. Bilinear stays here because the call and the inside flags cost more than its four
  /// taps: measured on a quiet machine, the dispatched bilinear_row made bench_transform's
  /// homography 20% slower (179 ms against 148 ms, one thread, 2048x2048 uint8).
  using Ch = PixelChannelType_t<P>;
  static constexpr bool kRowKernel = kBicubic && detail::IsInterpolationKernelChannel_v<Ch> &&
                                     (std::is_same_v<P, Ch> || detail::IsColorPixel_v<P>);

  /// The kernel computes the pixels whose taps are all in win, then the edge path the rest.
  void kernel_row(double const* sx, double const* sy, int32 n, P* out, int32 p, Window const& win) const {
    constexpr int32 N = int32(PixelNumChannels_v<P>);
    static_assert(sizeof(P) == N * sizeof(Ch), "kernel pixels are their channels only");
    detail::SampleWindow<Ch> const kw{reinterpret_cast<Ch const*>(win.ptr + p * win.ps), win.cs * N, win.rs * N,
                                      win.x0, win.y0, win.w, win.h, N};
    constexpr int32 kChunk = 256;
    unsigned char inside[kChunk];
    for (int32 i0 = 0; i0 < n; i0 += kChunk) {
      int32 const m = std::min(kChunk, n - i0);
      Ch* const o = reinterpret_cast<Ch*>(out + i0);
      detail::bicubic_row(kw, sx + i0, sy + i0, m, o, inside);  // kRowKernel: bicubic only
      for (int32 k = 0; k < m; ++k)
        if (!inside[k]) out[i0 + k] = sample_edge(sx[i0 + k], sy[i0 + k], p, win);
    }
  }

  /// For m positions: whether all taps lie in [xlo, xhi) x [ylo, yhi), the first tap's
  /// column and row relative to (x0, y0), and the fractions; outside positions get a
  /// harmless stand-in. Branch-free on distinct arrays, so it vectorizes (not inlined: in
  /// the row loop GCC 12 no longer vectorizes it).
  [[gnu::noinline]] static void places(double const* __restrict sx, double const* __restrict sy, int32 m, double xlo, double xhi,
                     double ylo, double yhi, int32 x0, int32 y0, int32* __restrict cx, int32* __restrict cy,
                     F* __restrict fx, F* __restrict fy, unsigned char* __restrict inside) {
    for (int32 k = 0; k < m; ++k) {
      double const x = sx[k], y = sy[k];
      bool const in = (x >= xlo) & (x < xhi) & (y >= ylo) & (y < yhi);
      double const xs = in ? x : xlo, ys = in ? y : ylo;
      double const xr = kNearest ? xs + 0.5 : xs, yr = kNearest ? ys + 0.5 : ys;
      int32 const ix = int32(xr), iy = int32(yr);  // xr, yr >= 0: truncation is floor
      cx[k] = ix - x0;
      cy[k] = iy - y0;
      fx[k] = F(xs - double(ix));
      fy[k] = F(ys - double(iy));
      inside[k] = in;
    }
  }

  /// One output row: n pixels at source positions sx, sy, into out.
  template <bool kUnit> void row_loop(double const* sx, double const* sy, int32 n, P* out, int32 p, Window const& win) const {
    if constexpr (kRowKernel) {
      if (win.ptr) {
        kernel_row(sx, sy, n, out, p, win);
        return;
      }
    }
    double const off = kNearest ? -0.5 : 0.0;
    // Positions whose every tap is in win (its x0, y0 are >= 0, so truncation is floor).
    double const xlo = win.x0 + kBefore + off, xhi = win.x0 + win.w - kAfter + off;
    double const ylo = win.y0 + kBefore + off, yhi = win.y0 + win.h - kAfter + off;
    std::ptrdiff_t const cs = kUnit ? 1 : win.cs, rs = win.rs;
    P const* const base = win.ptr ? win.ptr + p * win.ps : nullptr;
    int32 const x0 = win.x0, y0 = win.y0;
    // In chunks: first the taps' places and the fractions of a chunk of positions (pure
    // arithmetic on locals, which vectorizes; outside positions get a harmless stand-in),
    // then the taps.
    constexpr int32 kChunk = 128;
    alignas(64) int32 cx[kChunk], cy[kChunk];
    alignas(64) F fx[kChunk], fy[kChunk];
    alignas(64) unsigned char inside[kChunk];
    for (int32 i0 = 0; i0 < n; i0 += kChunk) {
      int32 const m = std::min(kChunk, n - i0);
      places(sx + i0, sy + i0, m, xlo, xhi, ylo, yhi, x0, y0, cx, cy, fx, fy, inside);
      for (int32 k = 0; k < m; ++k) {
        if (inside[k]) [[likely]] {
          P const* const c = base + cx[k] * cs + cy[k] * rs;
          auto tap = [c, cs, rs](int32 a, int32 b) -> P const& { return c[a * cs + b * rs]; };
          out[i0 + k] = combine(fx[k], fy[k], tap);
        } else {
          out[i0 + k] = sample_edge(sx[i0 + k], sy[i0 + k], p, win);
        }
      }
    }
  }

  /// The pixels of bbox, in strips of at most kStrip columns, row after row in each.
  void run(BBox2i const& bbox, Out const& dest, Window const& win) const {
    int32 const sw = std::min(bbox.width(), kStrip);
    ScratchArray<double> sx{std::size_t(sw)}, sy{std::size_t(sw)};  // the thread's arena (Core/ScratchArena.h)
    for (int32 x0 = bbox.min().x(); x0 < bbox.max().x(); x0 += sw) {
      int32 const w = std::min(sw, bbox.max().x() - x0);
      for (int32 y = bbox.min().y(); y < bbox.max().y(); ++y) {
        m_func.reverse_row(x0, y, w, sx.data(), sy.data());
        for (int32 p = 0; p < planes(); ++p) {
          P* const out = dest.at(x0, y, p);
          if (win.cs == 1) row_loop<true>(sx.data(), sy.data(), w, out, p, win);
          else row_loop<false>(sx.data(), sy.data(), w, out, p, win);
        }
      }
    }
  }

  /// Writes the pixels of bbox into dest.
  void render(BBox2i const& bbox, Out const& dest) const {
    if (bbox.empty()) return;
    if (m_child.cols() == 0 || m_child.rows() == 0) {  // zero extension of nothing
      for (int32 p = 0; p < planes(); ++p)
        for (int32 y = bbox.min().y(); y < bbox.max().y(); ++y)
          std::fill_n(dest.at(bbox.min().x(), y, p), bbox.width(), P{});
      return;
    }
    if constexpr (HasStrides_v<ViewT>) {
      BBox2i const all(0, 0, m_child.cols(), m_child.rows());
      run(bbox, dest, Window(detail::memory_window(m_child, all), 0, 0));
    } else {
      // The rasterizer hands this view the square tiles of its hint. A larger request (from a
      // caller that does not tile: a type-erased ref, a whole-image read) is cut into those
      // tiles, so that no part materializes an input region much larger than itself.
      Vector2i const tile = tile_size_of(tile_hint, bbox.width(), bbox.height());
      if (bbox.width() > tile.x() || bbox.height() > tile.y()) {
        BlockGrid const grid(bbox.width(), bbox.height(), tile);
        for (std::size_t k = 0; k < grid.size(); ++k) {
          BBox2i const t = grid.bbox(k);
          render(BBox2i(bbox.min().x() + t.min().x(), bbox.min().y() + t.min().y(), t.width(), t.height()), dest);
        }
        return;
      }
      BBox2i const need = source_bbox(bbox);
      if (need.empty() || double(need.width()) * double(need.height()) > double(kMaxSourcePixels)) {
        run(bbox, dest, Window{});
        return;
      }
      BufferView<P> const src = make_buffer_view(m_child, need);
      run(bbox, dest, Window(detail::memory_window(src.buffer(), BBox2i(0, 0, need.width(), need.height())),
                                     need.min().x(), need.min().y()));
    }
  }

  ViewT m_child;
  TransformT m_func;
  int32 m_cols, m_rows;
};

/// The rasterizer hands a transform the windows of a memory destination to write directly.
template <class V, TransformFunctor T, InterpolationMode I, EdgeExtensionMode E>
struct PrefersDirectRasterize<TransformView<V, T, I, E>> : std::true_type {};

/// `image` warped by `func`: pixel (x, y) is image interpolated at func.reverse((x, y)).
/// The output has the input's size unless cols and rows are given; crop it anywhere.
/// Defaults: ZeroEdgeExtension (as translate(); the spec's transform(im, TranslateTransform)
/// equals translate(im, ...)) and BilinearInterpolation.
template <ImageViewConcept V, TransformFunctor T, EdgeExtensionMode E, InterpolationMode I>
TransformView<V, T, I, E> transform(V const& image, T const& func, int32 cols, int32 rows, E, I) {
  return TransformView<V, T, I, E>(image, func, cols, rows);
}
template <ImageViewConcept V, TransformFunctor T, EdgeExtensionMode E, InterpolationMode I>
TransformView<V, T, I, E> transform(V const& image, T const& func, E edge, I interp) {
  return transform(image, func, image.cols(), image.rows(), edge, interp);
}
template <ImageViewConcept V, TransformFunctor T, EdgeExtensionMode E>
auto transform(V const& image, T const& func, E edge) {
  return transform(image, func, edge, BilinearInterpolation());
}
template <ImageViewConcept V, TransformFunctor T, InterpolationMode I>
auto transform(V const& image, T const& func, I interp) {
  return transform(image, func, ZeroEdgeExtension(), interp);
}
template <ImageViewConcept V, TransformFunctor T> auto transform(V const& image, T const& func) {
  return transform(image, func, ZeroEdgeExtension(), BilinearInterpolation());
}
template <ImageViewConcept V, TransformFunctor T, EdgeExtensionMode E>
auto transform(V const& image, T const& func, int32 cols, int32 rows, E edge) {
  return transform(image, func, cols, rows, edge, BilinearInterpolation());
}
template <ImageViewConcept V, TransformFunctor T>
auto transform(V const& image, T const& func, int32 cols, int32 rows) {
  return transform(image, func, cols, rows, ZeroEdgeExtension(), BilinearInterpolation());
}

} // namespace vw

#endif // VW_IMAGE_TRANSFORMVIEW_H
