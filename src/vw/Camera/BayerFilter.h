// Demosaicing of raw sensor images behind a Bayer colour filter (guide section 7.4.1).
//
//   ImageView<uint8> raw;                  // one value per photosite
//   read_image(raw, "frame.pgm");
//   ImageView<PixelRGB<uint8>> rgb = inverse_bayer_filter(raw, BayerPattern::GRBG);
//
// BayerPattern names the colours of the top-left 2x2 block of the sensor, row by row
// (RGGB: R at (0,0), G at (1,0) and (0,1), B at (1,1)). The filter is lazy: it returns a
// view that computes the tile it is asked for (so assignment rasterizes it tile by tile in
// parallel, and a crop of it computes only the crop). Pixels keep the input's channel type:
// integer results are rounded to nearest and saturated, floating results are neither.
//
// The method is gradient-corrected linear interpolation (Malvar, He & Cutler, "High-quality
// linear interpolation for demosaicing of Bayer-patterned color images", ICASSP 2004): a
// missing colour is the bilinear average of its nearest samples plus a gain times a discrete
// Laplacian of the colour that IS sampled at the pixel, over a 5x5 neighbourhood. Why: the
// bilinear average of a smooth signal f over neighbours at distance 1 errs by its curvature
// (the mean of f(-1) and f(1) is f(0) + f''(0)/2 + O(h^4)), and in natural images the colour
// channels' curvatures are nearly equal, so the curvature of the sampled channel corrects the
// average of another. The weights, in sixteenths (c: the pixel, a1: the sum of its 4 axial
// neighbours, h1 / v1: of the horizontal / vertical pair of them, d: of the 4 diagonal ones,
// h2 / v2: of the pairs at distance 2 horizontally / vertically). Second-order Taylor
// expansions about the pixel (f(1, 0) + f(-1, 0) = 2f + fxx, and so on) give the errors and
// the corrections noted:
//
//   G at an R or B pixel          4 a1 + [8c - 2 (h2 + v2)]
//       4 a1 / 16 = f + (fxx + fyy) / 4; the bracket is -2 (h2 + v2 - 4c) = -8 (fxx + fyy).
//   R (B) at a G pixel whose row has R (B) neighbours
//                                 8 h1 + [10c - 2 d - 2 h2 + v2]
//       8 h1 / 16 = f + fxx / 2; the bracket is -2 (d - 4c) - 2 (h2 - 2c) + (v2 - 2c), with
//       d - 4c = 2 (fxx + fyy), h2 - 2c = 4 fxx, v2 - 2c = 4 fyy: the fyy terms cancel and it
//       is -12 fxx, a curvature along the row built from every G sample of the 5x5 window.
//   the same at a G pixel whose column has R (B) neighbours: transposed (h and v swap).
//   B at R (R at B)               4 d + [12c - 3 (h2 + v2)]
//       4 d / 16 = f + (fxx + fyy) / 2; the bracket is -3 (h2 + v2 - 4c) = -12 (fxx + fyy).
//
// So the corrections are -(1/2), -(3/4) and -(3/4) times the curvature of the sampled
// colour, where exact cancellation of the bilinear error on quadratics would take -(1/4),
// -(1/2), -(1/2). The larger gains are Malvar et al.'s (their alpha = 1/2, beta = 5/8,
// gamma = 3/4 on the Laplacians above), fitted by least squares to the Kodak photographs. On
// the opencv-doc JPEGs of the tests (whose chroma is subsampled) the Taylor gains score about
// the same, +0.5 dB on fruits.jpg and building.jpg, -0.4 dB on baboon.jpg; we keep the
// published ones, measured on uncompressed images. Each kernel's weights sum to 16, so a flat
// colour comes out exactly.
// Edges are extended by reflection about the border pixel (-1 reads 1, n reads n - 2), which
// keeps the Bayer phase.
//
// The kernels (BayerFilter.cc) work on pixel pairs (chroma, green) of a row, so the phase is
// chosen per row, not per pixel; for uint8 and uint16 they are SIMD (Google Highway, the
// instruction set chosen at run time), the other channel types and the two columns at each
// edge take a scalar path with the same integers. The mosaic's rows are read where they are
// when the child is in memory, and a memory destination is written in place.
#ifndef VW_CAMERA_BAYERFILTER_H
#define VW_CAMERA_BAYERFILTER_H

#include <vw/Core/Exception.h>
#include <vw/Core/ScratchArena.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/EdgeExtension.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/PixelColor.h>
#include <vw/Image/PixelTypeInfo.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

namespace vw {
namespace camera {

/// The colours of the top-left 2x2 block of a Bayer mosaic, row by row.
enum class BayerPattern { RGGB, BGGR, GRBG, GBRG };

/// The colour (0 red, 1 green, 2 blue) that `pattern` samples at pixel (x, y).
constexpr int bayer_color(BayerPattern pattern, int64 x, int64 y) {
  constexpr int table[4][4] = {{0, 1, 1, 2}, {2, 1, 1, 0}, {1, 0, 2, 1}, {1, 2, 0, 1}};
  return table[int(pattern)][(y & 1) * 2 + (x & 1)];
}

namespace detail {

/// Demosaics the w x h region whose top-left pixel is (x0, y0) of a mosaic of `cols` columns
/// (BayerFilter.cc). rows[j], for j < h + 4, is the mosaic's row y0 - 2 + j, already
/// reflected at the top and bottom edges; it points at column c0 and holds columns
/// [c0, c1), which must contain every column the region reads (the reflection at the left
/// and right edges is the kernel's). Out rows are `ostride` pixels apart.
template <class T>
void bayer_demosaic_rows(T const* const* rows, int32 c0, int32 c1, int32 cols, int32 x0, int32 w, int32 y0,
                         int32 h, BayerPattern pattern, PixelRGB<T>* out, std::ptrdiff_t ostride);

// Defined in BayerFilter.cc for the channel types int8 .. uint64, float and double.

/// The instruction sets (Highway's HWY_* target bits) the SIMD kernels were compiled for; the
/// best one the CPU has runs. For tests, which try each (hwy::SetSupportedTargetsForTest).
int64_t bayer_simd_targets();

/// [lo, hi) of the indices that [a, b) reads with reflection about the edges of [0, n)
/// (a >= -2, b <= n + 2 and [a, b) reaching into [0, n)).
inline std::pair<int32, int32> bayer_reflected_range(int32 a, int32 b, int32 n) {
  int32 lo = std::max(a, 0), hi = std::min(b, n);
  for (int32 i : {a, a + 1, b - 2, b - 1})
    if (i >= a && i < b) {
      int32 const m = ReflectEdgeExtension::map(i, n);
      lo = std::min(lo, m), hi = std::max(hi, m + 1);
    }
  return {lo, hi};
}

template <class P>
concept BayerInputPixel = PixelNumChannels_v<std::remove_cvref_t<P>> == 1 &&
                          std::is_arithmetic_v<PixelChannelType_t<std::remove_cvref_t<P>>>;

} // namespace detail

/// The lazy demosaicing view inverse_bayer_filter returns (see the header comment).
template <class ViewT> class BayerFilterView : public ImageViewBase<BayerFilterView<ViewT>> {
public:
  using channel_type = PixelChannelType_t<typename ViewT::pixel_type>;
  using pixel_type = PixelRGB<channel_type>;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;

  BayerFilterView(ViewT child, BayerPattern pattern) : m_child(std::move(child)), m_pattern(pattern) {
    if (m_child.planes() != 1)
      vw_throw(ArgumentErr() << "inverse_bayer_filter: the mosaic must have one channel and one plane, not "
                             << m_child.planes() << " planes");
  }

  int32 cols() const { return m_child.cols(); }
  int32 rows() const { return m_child.rows(); }
  int32 planes() const { return 1; }
  BayerPattern pattern() const { return m_pattern; }
  /// Reads its child at other positions than the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_child, dest)); }
  ViewT const& child() const { return m_child; }

  /// The region of the child that the pixels of `out` read: `out` grown by 2 on every side,
  /// with what falls outside the mosaic reflected back in (empty for an empty `out`).
  BBox2i source_bbox(BBox2i const& out) const {
    if (out.empty() || cols() == 0 || rows() == 0) return BBox2i();
    auto const [x_lo, x_hi] = detail::bayer_reflected_range(out.min().x() - 2, out.max().x() + 2, cols());
    auto const [y_lo, y_hi] = detail::bayer_reflected_range(out.min().y() - 2, out.max().y() + 2, rows());
    return BBox2i(x_lo, y_lo, x_hi - x_lo, y_hi - y_lo);
  }

  /// One pixel (computes its 5x5 neighbourhood: rasterize whole regions instead).
  pixel_type operator()(int32 x, int32 y, int32 = 0) const { return prerasterize(BBox2i(x, y, 1, 1))(x, y); }

  prerasterize_type prerasterize(BBox2i const& bbox) const {
    ImageView<pixel_type> out = vw::detail::scratch_image<pixel_type>(bbox.width(), bbox.height(), 1);
    if (!bbox.empty()) compute(out.data(), out.rstride(), bbox);
    return prerasterize_type(std::move(out), bbox.min().x(), bbox.min().y(), cols(), rows());
  }
  /// Writes the bbox region into dest: straight into its memory when its rows are
  /// contiguous RGB pixels of the channel type (an ImageView, a window of one), which saves
  /// prerasterize's copy (the rasterizer asks for this: PrefersDirectRasterize below).
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    vw::detail::check_rasterize_sizes(1, bbox, dest.cols(), dest.rows(), dest.planes());
    if (auto const d = vw::detail::direct_rows<pixel_type>(dest)) {
      if (!bbox.empty()) compute(d->data, d->rstride, bbox);
    } else {
      vw::rasterize(prerasterize(bbox), dest, bbox);
    }
  }

private:
  using T = channel_type;

  /// The pixels of bbox into out, whose rows are ostride pixels apart.
  void compute(pixel_type* out, std::ptrdiff_t ostride, BBox2i const& bbox) const {
    int32 const W = cols(), H = rows();
    if (W == 0 || H == 0) vw_throw(ArgumentErr() << "inverse_bayer_filter: an empty mosaic has no pixels");
    int32 const y0 = bbox.min().y(), h = bbox.height();
    BBox2i const src = source_bbox(bbox);
    int32 const c0 = src.min().x(), sw = src.width(), r0 = src.min().y();
    auto const pre = m_child.prerasterize(src);
    using Row = decltype(pre.row(0, 0));
    // Rows of the channel type in memory are read where they are; any other child's rows
    // are first copied into a row buffer.
    constexpr bool in_memory = requires { Row::unit_stride; } &&
                               std::is_same_v<decltype(std::declval<Row>()[0]), T&>;
    std::vector<T const*> src_rows(std::size_t(h) + 4);
    ScratchArray<T> copied;  // the copied rows of a child not in memory (Core/ScratchArena.h)
    if constexpr (in_memory) {
      for (int32 j = 0; j < h + 4; ++j) src_rows[j] = &pre.row(ReflectEdgeExtension::map(y0 - 2 + j, H), 0)[c0];
    } else {
      copied.resize(std::size_t(sw) * std::size_t(src.height()));
      for (int32 r = 0; r < src.height(); ++r) {
        auto const row = pre.row(r0 + r, 0);
        T* dst = copied.data() + std::ptrdiff_t(r) * sw;
        for (int32 i = 0; i < sw; ++i) {
          auto const& v = row[c0 + i];
          if constexpr (IsCompound_v<std::remove_cvref_t<decltype(v)>>) dst[i] = T(v[0]);
          else dst[i] = T(v);
        }
      }
      for (int32 j = 0; j < h + 4; ++j)
        src_rows[j] = copied.data() + std::ptrdiff_t(ReflectEdgeExtension::map(y0 - 2 + j, H) - r0) * sw;
    }
    detail::bayer_demosaic_rows<T>(src_rows.data(), c0, c0 + sw, W, bbox.min().x(), bbox.width(), y0, h, m_pattern, out,
                                   ostride);
  }

  ViewT m_child;
  BayerPattern m_pattern;
};

} // namespace camera

/// The rasterizer lets the Bayer view write a memory destination's tiles itself.
template <class ViewT> struct PrefersDirectRasterize<camera::BayerFilterView<ViewT>> : std::true_type {};

namespace camera {

/// The colour image behind the Bayer mosaic `image` (one channel, one plane; any channel
/// type), as a lazy view of PixelRGB of that channel type. ArgumentErr for a multi-plane
/// image; a pixel type with several channels does not compile.
template <ImageViewConcept ViewT>
  requires detail::BayerInputPixel<typename ViewT::pixel_type>
BayerFilterView<ViewT> inverse_bayer_filter(ViewT const& image, BayerPattern pattern = BayerPattern::RGGB) {
  return BayerFilterView<ViewT>(image, pattern);
}

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_BAYERFILTER_H
