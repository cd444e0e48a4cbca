// Every flag a view or a row accessor can declare, in one place. The view protocol itself
// (pixel_type, result_type, cols/rows/planes, operator(), row, prerasterize, rasterize) is in
// ImageViewBase.h; these are the optional facts the rasterizer and the manipulation functions
// look for. A new view declares none of them and is right; each one it declares makes some
// path faster or some call cheaper. docs/how-it-works.md, "View traits", is the same list
// for readers.
//
//   trait                      declared by                           read by
//   unit_stride (row member)   memory rows: ContiguousRow, OffsetRow rasterize_rows: whole-row memmove
//   HasRawRows<V>              ImageView, BufferView                 FilterSource: reads child rows in place
//   HasStrides<V>              ImageView, StridedView                Manipulation.h (strided crop, transpose,
//                                                                    ...), TransformView, DiskImageView,
//                                                                    write_image: address the pixels directly
//   PrefersDirectRasterize<V>  ImageViewRef, BlockRasterizeView,     rasterize: calls
//                              DiskImageView, Bayer, filters,        view.rasterize(window of dest, tile)
//                              TransformView
//   tile_hint (member)         TransformView, FFTConvolutionView,    rasterize: tile shape (TileHint.h;
//                              BlockRasterizeView (squares)          default bands, strictest child wins)
//   real_coordinates (member)  InterpolationView, ImageViewRef       ImageViewRef: forwards view(x, y) at
//                                                                    double positions
//   prerasterize_type (member) every library view                   nobody: the spec's documented name for
//                                                                    what prerasterize() returns
//   source_bbox(out) (member)  every view reading other positions    prerasterize (its own child region),
//                                                                    tests, users sizing a crop
//
// Defaults: every trait is false (absent). The two memory traits are promises about the
// pixels' addresses; declaring one for a view that does not keep them breaks the code that
// reads it, so declare them only for views over memory.
#ifndef VW_IMAGE_VIEWTRAITS_H
#define VW_IMAGE_VIEWTRAITS_H

#include <vw/Image/TileHint.h>
#include <vw/Math/BBox.h>

#include <cstddef>
#include <optional>
#include <type_traits>
#include <utility>

namespace vw {

template <class PixelT> class ImageView;
template <class PixelT> class StridedView;
template <class PixelT> class BufferView;

// ---- Row accessors ------------------------------------------------------------------------

/// A row accessor r declares `static constexpr bool unit_stride = true;` when r[x] is a
/// reference to memory and &r[x] + 1 == &r[x + 1]: the rasterizer then copies a span of such
/// a row into another such row of the same trivially copyable pixel type with one memmove
/// (an element loop over 3-byte pixels does not vectorize). Default: false (element loop).
template <class Row>
inline constexpr bool IsUnitStrideRow_v = requires { requires bool(Row::unit_stride); };

// ---- Memory views -------------------------------------------------------------------------

/// "Has raw rows": view(x, y, p) is a reference to a pixel in memory, row(y, p) is a
/// unit_stride row, and &view(x, y, p) + i == &view(x + i, y, p) over every region the view
/// can be read in. Code that reads a child's rows in place, without copying them, asks for
/// it (the filters' FilterSource). The view need not have data() or strides: BufferView
/// holds one region of a larger image, indexed in that image's coordinates. Default: false.
/// Declared by ImageView and BufferView (below); specialize it for a new view over memory.
template <class V> struct HasRawRows : std::false_type {};

/// "Has strides": the view is all of its pixels at data() + x * cstride() + y * rstride() +
/// p * pstride() (in pixels, any sign), for x < cols(), y < rows(), p < planes(), and owns
/// or shares them (Manipulation.h's strided views keep the owner alive). Code that
/// addresses the pixels itself asks for it: crop, transpose, flips, rotations, subsample
/// and channel selection return a StridedView for such a view (and a lazy view for any
/// other); TransformView reads it without prerasterizing; DiskImageView reads files into it
/// and write_image writes it out directly. Default: false. Declared by ImageView and
/// StridedView (below).
template <class V> struct HasStrides : std::false_type {};

template <class P> struct HasRawRows<ImageView<P>> : std::true_type {};
template <class P> struct HasRawRows<BufferView<P>> : std::true_type {};
template <class P> struct HasStrides<ImageView<P>> : std::true_type {};
template <class P> struct HasStrides<StridedView<P>> : std::true_type {};

template <class V> inline constexpr bool HasRawRows_v = HasRawRows<std::remove_cvref_t<V>>::value;
template <class V> inline constexpr bool HasStrides_v = HasStrides<std::remove_cvref_t<V>>::value;

// ---- Rasterization ------------------------------------------------------------------------

/// True when view.rasterize(dest, bbox) into a memory destination beats prerasterize(bbox)
/// followed by the row loops, because it writes dest directly and saves a copy (a type-erased
/// ref runs its wrapped view's own rasterize; a block cache or a file copies its blocks).
/// rasterize then hands the view a window of the destination. Default: false.
/// Declared beside ImageViewRef, BlockRasterizeView and DiskImageView.
template <class V> struct PrefersDirectRasterize : std::false_type {};

namespace detail {
/// Where a view that PrefersDirectRasterize writes: pixel (i, j, p) of the destination at
/// data[i + j * rstride + p * pstride].
template <class PixelT> struct DirectRows {
  PixelT* data;
  std::ptrdiff_t rstride, pstride;
};
/// The destination's memory when its pixels are PixelT with unit column stride (an
/// ImageView, a window of one): such views write it directly, saving the copy out of a tile
/// buffer. Otherwise nullopt, and the view goes through its prerasterize.
template <class PixelT, class DestT> std::optional<DirectRows<PixelT>> direct_rows(DestT const& dest) {
  if constexpr (requires { dest.cstride(); dest.rstride(); } && std::is_same_v<decltype(dest.data()), PixelT*>) {
    if (dest.cstride() == 1) {
      std::ptrdiff_t pstride = 0;
      if constexpr (requires { dest.pstride(); }) pstride = dest.pstride();
      return DirectRows<PixelT>{dest.data(), dest.rstride(), pstride};
    }
  }
  return std::nullopt;
}
} // namespace detail

/// What prerasterize() of a V returns. A view states it as `using prerasterize_type = ...;`
/// (the spec's form, chapter 14.1); the library reads the return type itself, so the
/// declaration documents and must match (the tests check it for the library's views).
/// Per-pixel and manipulation views return themselves over their children's prerasterized
/// forms; neighbourhood views (filters, transforms, edge extension) return a BufferView of
/// the region computed once; memory views return themselves.
template <class V>
using prerasterize_t = std::remove_cvref_t<decltype(std::declval<V const&>().prerasterize(BBox2i()))>;

// ---- Coordinates --------------------------------------------------------------------------

/// A view declares `static constexpr bool real_coordinates = true;` when view(x, y, p)
/// accepts double x, y (interpolating); an ImageViewRef of it forwards such reads instead of
/// refusing them. Default: false.
template <class V>
concept HasRealCoordinates = requires { requires std::remove_cvref_t<V>::real_coordinates; };

/// A view that reads its child at other positions than the pixel it computes states which:
/// `BBox2i source_bbox(BBox2i const& out) const` is the smallest box of the child's pixels
/// (child coordinates, after edge extension is folded in) that computing the pixels of out
/// reads, empty when they read none. Its prerasterize(out) asks the child for that box only.
template <class V>
concept HasSourceBBox = requires(std::remove_cvref_t<V> const& v, BBox2i const& b) {
  { v.source_bbox(b) } -> std::convertible_to<BBox2i>;
};

} // namespace vw

#endif // VW_IMAGE_VIEWTRAITS_H
