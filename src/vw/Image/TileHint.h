// Tile-shape hints: the shape of tile a view computes best in, which the rasterizer
// (Rasterize.h) cuts the output into, in the spirit of libvips' demand hints.
//
//   struct MyNeighbourhoodView : ImageViewBase<MyNeighbourhoodView> {
//     static constexpr TileHint tile_hint = TileHint::squares;
//     ...
//   };
//   tile_hint_v<decltype(transform(a, t) * 2)>   // squares: the strictest of its parts
//
// - bands: full-width bands of rows (about 64K pixels each). Per-pixel views and memory: a
//   long row is the best inner loop, and a band streams through memory once.
// - squares: square tiles (256 x 256). Views whose tiles pay for a margin or a region of input
//   around them: transforms (the input region grows with the tile's diagonal under a
//   rotation) and FFT convolution (each tile pads by the kernel on every side). Block caches
//   ask for them too, so tiles fall on their blocks. The spatial filters do not: over memory,
//   full-width bands redo no work and keep rows long (measured: squares cost them 20-45%);
//   over a transform they take its squares.
// A view states its own hint with `static constexpr TileHint tile_hint`; without one it
// asks for bands. A view type's hint is the strictest of its own and those of the views among
// its template arguments, so a composed view takes its children's strictest hint without
// saying anything. A type-erased view (ImageViewRef) knows its hint only at run time: it
// answers runtime_tile_hint(), and tile_hint_of(view) is what the rasterizer uses.
// RasterizeOptions::tile_size overrides the hint.
#ifndef VW_IMAGE_TILEHINT_H
#define VW_IMAGE_TILEHINT_H

#include <vw/FundamentalTypes.h>
#include <vw/Math/Vector.h>

#include <algorithm>
#include <concepts>
#include <type_traits>

namespace vw {

/// The tile shape a view asks for, from the least to the most strict.
enum class TileHint : uint8 { bands = 0, squares = 1 };

/// The stricter of two hints (what a view of both asks for).
constexpr TileHint operator|(TileHint a, TileHint b) { return a < b ? b : a; }

/// Pixels per tile the rasterizer aims at, and the side of a square tile.
inline constexpr int32 tile_pixels = 65536;
inline constexpr int32 square_tile_side = 256;

/// The tile size of a hint over a cols x rows image (clipped to the image).
constexpr Vector2i tile_size_of(TileHint hint, int32 cols, int32 rows) {
  if (hint == TileHint::squares)
    return Vector2i(std::clamp(square_tile_side, 1, std::max(cols, 1)), std::clamp(square_tile_side, 1, std::max(rows, 1)));
  int32 const c = std::max(cols, 1);
  return Vector2i(c, std::clamp(tile_pixels / c, 1, std::max(rows, 1)));
}

namespace detail {
template <class T> struct TileHintOf;

/// The hint a type states itself (bands if none).
template <class T> constexpr TileHint own_tile_hint() {
  if constexpr (requires { { T::tile_hint } -> std::convertible_to<TileHint>; })
    return T::tile_hint;
  else
    return TileHint::bands;
}

/// Types the hint is looked for in: views (they have a pixel type and a size).
template <class T>
concept HintedView = requires(T const& v) {
  typename T::pixel_type;
  v.cols();
  v.rows();
};

template <class T> constexpr TileHint hint_of_argument() {
  if constexpr (HintedView<T>) return TileHintOf<T>::value;
  else return TileHint::bands;
}

template <class T> struct TileHintOf {
  static constexpr TileHint value = own_tile_hint<T>();
};
template <template <class...> class C, class... A> struct TileHintOf<C<A...>> {
  static constexpr TileHint value = (own_tile_hint<C<A...>>() | ... | hint_of_argument<A>());
};
} // namespace detail

/// The tile shape the view type V asks for (see the top of this file).
template <class V> inline constexpr TileHint tile_hint_v = detail::TileHintOf<std::remove_cvref_t<V>>::value;

/// The tile shape the view v asks for: tile_hint_v of its type, made stricter by
/// `TileHint runtime_tile_hint() const` for a view whose hint is known only at run time (an
/// ImageViewRef gives its held view's; a filter forwards its child's). The rasterizer asks this.
template <class V> constexpr TileHint tile_hint_of(V const& v) {
  if constexpr (requires { { v.runtime_tile_hint() } -> std::convertible_to<TileHint>; })
    return tile_hint_v<V> | v.runtime_tile_hint();
  else
    return tile_hint_v<V>;
}

} // namespace vw

#endif // VW_IMAGE_TILEHINT_H
