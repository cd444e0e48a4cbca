// Image operations on pixel validity (table 4.11, section 4.5). Every function returns a lazy
// view; only edge_mask reads more than the pixel it writes (where its border scans stop,
// found once per view over the whole image).
//
//   create_mask(im[, value])      PixelMask view: pixels equal to value (default zero) invalid
//   create_mask(im, lo, hi)       pixels with a channel outside [lo, hi] invalid
//   apply_mask(im[, value])       unmasked view: invalid pixels become value (default zero)
//   copy_mask(im, mask)           im's values with mask's validity
//   mask_to_alpha(im)             PixelMask<PixelGray<T>> -> PixelGrayA<T>,
//                                 PixelMask<PixelRGB<T>> -> PixelRGBA<T> (premultiplied)
//   alpha_to_mask(im)             the reverse: alpha 0 invalid
//   edge_mask(im[, value])        value pixels reached from the border along a row or a
//                                 column invalid, and the first other pixel met
//   invert_mask(im), validate_mask(im), invalidate_mask(im)
//   union_mask(im, mask)          valid where either is valid, with im's values
//   intersect_mask(im, mask)      valid where both are valid, with im's values
//
// Pixel values given as a scalar to an image of compound pixels stand for every channel:
// create_mask(rgb, 0) masks black pixels, apply_mask(rgb_masked, 1.0) fills with white.
// Inputs may be masked or not; an unmasked pixel is valid. The result of a masking function
// is PixelMask<U> where U is the input's pixel type without its mask.
#ifndef VW_IMAGE_MASK_VIEWS_H
#define VW_IMAGE_MASK_VIEWS_H

#include <vw/Core/Exception.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/PixelTypes.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <mutex>
#include <type_traits>
#include <utility>
#include <vector>

namespace vw {

namespace detail {

template <class V> using view_unmasked_t = UnmaskedPixelType_t<view_pixel_t<V>>;

/// A pixel of type U from a value: a scalar stands for every channel of a compound U.
template <class U, class T> constexpr U broadcast_pixel(T const& value) {
  if constexpr (IsCompound_v<U> && Scalar<T>) {
    using Ch = PixelChannelType_t<U>;
    U result;
    for (std::size_t i = 0; i < PixelNumChannels_v<U>; ++i) result[i] = static_cast<Ch>(value);
    return result;
  } else if constexpr (IsMasked_v<T>) {
    return static_cast<U>(value.child());
  } else {
    return static_cast<U>(value);
  }
}

/// Every channel of a compound or scalar pixel satisfies pred(channel, i).
template <class U, class Pred> constexpr bool all_channels(U const& p, Pred&& pred) {
  using Ch = PixelChannelType_t<U>;
  for (std::size_t i = 0; i < PixelNumChannels_v<U>; ++i)
    if (!pred(compound_select_channel<Ch const&>(p, i), i)) return false;
  return true;
}

template <class U> constexpr bool pixel_equal(U const& a, U const& b) {
  using Ch = PixelChannelType_t<U>;
  return all_channels(a, [&](Ch const& c, std::size_t i) {
    return c == compound_select_channel<Ch const&>(b, i);
  });
}

} // namespace detail

// ---- Functors ---------------------------------------------------------------------------

/// Valid unless the (valid) pixel equals value.
template <class U> struct CreateMaskFunctor {
  U value;
  template <class P> constexpr PixelMask<U> operator()(P const& p) const {
    auto const& v = detail::unmask(p);
    return PixelMask<U>::with_validity(v, is_valid(p) && !detail::pixel_equal<U>(v, value));
  }
};

/// Valid when the (valid) pixel's every channel i is in [low[i], high[i]].
template <class U> struct CreateRangeMaskFunctor {
  U low, high;
  template <class P> constexpr PixelMask<U> operator()(P const& p) const {
    using Ch = PixelChannelType_t<U>;
    auto const& v = detail::unmask(p);
    bool const inside = detail::all_channels(v, [&](Ch const& c, std::size_t i) {
      return !(c < compound_select_channel<Ch const&>(low, i)) &&
             !(compound_select_channel<Ch const&>(high, i) < c);
    });
    return PixelMask<U>::with_validity(v, is_valid(p) && inside);
  }
};

/// The value of a valid pixel, `value` for an invalid one.
template <class U> struct ApplyMaskFunctor {
  U value;
  template <class P> constexpr U operator()(P const& p) const {
    return is_valid(p) ? U(detail::unmask(p)) : value;
  }
};

/// a's value with b's validity.
struct CopyMaskFunctor {
  template <class A, class B> constexpr auto operator()(A const& a, B const& b) const {
    using U = UnmaskedPixelType_t<A>;
    return PixelMask<U>::with_validity(detail::unmask(a), is_valid(b));
  }
};

/// a's value, valid where a or (And: and) b is.
template <bool And> struct CombineMaskFunctor {
  template <class A, class B> constexpr auto operator()(A const& a, B const& b) const {
    using U = UnmaskedPixelType_t<A>;
    bool const valid = And ? (is_valid(a) && is_valid(b)) : (is_valid(a) || is_valid(b));
    return PixelMask<U>::with_validity(detail::unmask(a), valid);
  }
};

/// The pixel with its validity forced (Mode 0 invalid, 1 valid) or flipped (Mode 2).
template <int Mode> struct SetMaskFunctor {
  template <class P> constexpr auto operator()(P const& p) const {
    using U = UnmaskedPixelType_t<P>;
    bool const valid = Mode == 2 ? !is_valid(p) : Mode == 1;
    return PixelMask<U>::with_validity(detail::unmask(p), valid);
  }
};

namespace detail {
template <class C> struct AlphaOf;
template <class T> struct AlphaOf<PixelGray<T>> { using type = PixelGrayA<T>; };
template <class T> struct AlphaOf<PixelRGB<T>> { using type = PixelRGBA<T>; };
template <class T>
  requires Scalar<T>
struct AlphaOf<T> { using type = PixelGrayA<T>; };

template <class A> struct MaskOf;
template <class T> struct MaskOf<PixelGrayA<T>> { using type = PixelMask<PixelGray<T>>; };
template <class T> struct MaskOf<PixelRGBA<T>> { using type = PixelMask<PixelRGB<T>>; };
} // namespace detail

/// A valid pixel: its color with alpha ChannelRange max; an invalid one: all channels zero.
struct MaskToAlphaFunctor {
  template <class P> constexpr auto operator()(P const& p) const {
    using C = UnmaskedPixelType_t<P>;
    using R = typename detail::AlphaOf<C>::type;
    using Ch = PixelChannelType_t<R>;
    R r;
    if (!is_valid(p)) return r;
    auto const& v = detail::unmask(p);
    for (std::size_t i = 0; i + 1 < PixelNumChannels_v<R>; ++i)
      r[i] = compound_select_channel<Ch const&>(v, i);
    r[PixelNumChannels_v<R> - 1] = ChannelRange<Ch>::max();
    return r;
  }
};

/// Alpha 0: invalid (color zero). Otherwise valid, the color divided by the alpha fraction
/// (un-premultiplied; integer channels round to nearest), unchanged when opaque.
struct AlphaToMaskFunctor {
  template <class P> constexpr auto operator()(P const& p) const {
    using R = typename detail::MaskOf<P>::type;
    using Ch = PixelChannelType_t<P>;
    constexpr std::size_t n = PixelNumChannels_v<P> - 1;
    R r;
    Ch const a = p[n];
    if (a == Ch(0)) return r;
    r.validate();
    bool const opaque = a == ChannelRange<Ch>::max();
    for (std::size_t i = 0; i < n; ++i) {
      if (opaque) {
        r[i] = p[i];
      } else {
        double const c = double(p[i]) * double(ChannelRange<Ch>::max()) / double(a);
        if constexpr (std::is_integral_v<Ch>)
          r[i] = static_cast<Ch>(std::min(std::floor(c + 0.5), double(std::numeric_limits<Ch>::max())));
        else r[i] = static_cast<Ch>(c);
      }
    }
    return r;
  }
};

// ---- The functions of table 4.11 ----------------------------------------------------------

/// Lazy PixelMask view: pixels equal to value (every channel equal; a scalar value stands
/// for every channel) are invalid, and so are invalid pixels of a masked input.
template <ImageViewConcept V, class T> auto create_mask(V const& view, T const& value) {
  using U = detail::view_unmasked_t<V>;
  using F = CreateMaskFunctor<U>;
  return UnaryPerPixelView<V, F>(view, F{detail::broadcast_pixel<U>(value)});
}
/// Lazy PixelMask view: zero pixels are invalid.
template <ImageViewConcept V> auto create_mask(V const& view) {
  return create_mask(view, detail::view_unmasked_t<V>());
}

/// Lazy PixelMask view: valid where every channel c[i] has lo[i] <= c[i] <= hi[i] (bounds
/// inclusive; scalar bounds apply to every channel).
template <ImageViewConcept V, class LoT, class HiT>
auto create_mask(V const& view, LoT const& lo, HiT const& hi) {
  using U = detail::view_unmasked_t<V>;
  using F = CreateRangeMaskFunctor<U>;
  return UnaryPerPixelView<V, F>(
      view, F{detail::broadcast_pixel<U>(lo), detail::broadcast_pixel<U>(hi)});
}

/// Lazy unmasked view: valid pixels keep their value, invalid ones become value.
template <ImageViewConcept V, class T> auto apply_mask(V const& view, T const& value) {
  using U = detail::view_unmasked_t<V>;
  using F = ApplyMaskFunctor<U>;
  return UnaryPerPixelView<V, F>(view, F{detail::broadcast_pixel<U>(value)});
}
/// Lazy unmasked view: invalid pixels become zero.
template <ImageViewConcept V> auto apply_mask(V const& view) {
  return apply_mask(view, detail::view_unmasked_t<V>());
}

/// Lazy view: im's (unmasked) values with mask's validity. Same sizes, or ArgumentErr.
template <ImageViewConcept V, ImageViewConcept M> auto copy_mask(V const& im, M const& mask) {
  return BinaryPerPixelView<V, M, CopyMaskFunctor>(im, mask);
}

/// Lazy view: valid where im or mask is valid; im's values. Same sizes, or ArgumentErr.
template <ImageViewConcept V, ImageViewConcept M> auto union_mask(V const& im, M const& mask) {
  return BinaryPerPixelView<V, M, CombineMaskFunctor<false>>(im, mask);
}
/// Lazy view: valid where both im and mask are valid; im's values.
template <ImageViewConcept V, ImageViewConcept M> auto intersect_mask(V const& im, M const& mask) {
  return BinaryPerPixelView<V, M, CombineMaskFunctor<true>>(im, mask);
}

/// Lazy view: every pixel's validity flipped (an unmasked input becomes all invalid).
template <ImageViewConcept V> auto invert_mask(V const& view) {
  return UnaryPerPixelView<V, SetMaskFunctor<2>>(view);
}
/// Lazy view: every pixel valid (an unmasked input gains a mask).
template <ImageViewConcept V> auto validate_mask(V const& view) {
  return UnaryPerPixelView<V, SetMaskFunctor<1>>(view);
}
/// Lazy view: every pixel invalid, values kept.
template <ImageViewConcept V> auto invalidate_mask(V const& view) {
  return UnaryPerPixelView<V, SetMaskFunctor<0>>(view);
}

/// Lazy view: PixelMask<T> or PixelMask<PixelGray<T>> to PixelGrayA<T>, PixelMask<PixelRGB<T>>
/// to PixelRGBA<T>. Valid pixels are opaque, invalid ones all zero (transparent black, as
/// premultiplied alpha wants).
template <ImageViewConcept V> auto mask_to_alpha(V const& view) {
  return UnaryPerPixelView<V, MaskToAlphaFunctor>(view);
}
/// Lazy view: PixelGrayA<T> to PixelMask<PixelGray<T>>, PixelRGBA<T> to
/// PixelMask<PixelRGB<T>>; alpha 0 is invalid, other pixels are un-premultiplied.
/// alpha_to_mask(mask_to_alpha(m)) gives back m's valid pixels exactly.
template <ImageViewConcept V> auto alpha_to_mask(V const& view) {
  return UnaryPerPixelView<V, AlphaToMaskFunctor>(view);
}

// ---- edge_mask ----------------------------------------------------------------------------

namespace detail {
/// A pixel edge_mask may eat: invalid, or equal to value.
template <class U, class P> constexpr bool edge_blank(P const& p, U const& value) {
  return !is_valid(p) || pixel_equal<U>(unmask(p), value);
}
} // namespace detail

namespace detail {

/// Where edge_mask's four scans stop, per plane: in each row the first and last pixel that
/// is not blank (cols when the row has none), in each column the first and last such row
/// (rows when none). A pixel survives iff it lies strictly between both pairs.
struct EdgeMaskExtents {
  int32 cols = 0, rows = 0;
  std::vector<int32> row_first, row_last, col_first, col_last;  // [p * rows + y], [p * cols + x]
  bool keeps(int32 x, int32 y, int32 p) const {
    std::size_t const r = std::size_t(p) * rows + y, c = std::size_t(p) * cols + x;
    return row_first[r] < x && x < row_last[r] && col_first[c] < y && y < col_last[c];
  }
};

/// Scans the child once, in bands of rows read through prerasterize (bounded memory): every
/// row from both ends, and each column downward and then upward until it meets a pixel that
/// is not blank.
template <class ViewT, class U> EdgeMaskExtents find_edge_mask_extents(ViewT const& view, U const& value) {
  EdgeMaskExtents e;
  int32 const cols = e.cols = view.cols(), rows = e.rows = view.rows(), planes = view.planes();
  e.row_first.assign(std::size_t(rows) * planes, cols);
  e.row_last.assign(e.row_first.size(), -1);
  e.col_first.assign(std::size_t(cols) * planes, rows);
  e.col_last.assign(e.col_first.size(), -1);
  if (cols == 0 || rows == 0) return e;
  int32 const band = std::max<int32>(1, 65536 / cols);
  for (int32 p = 0; p < planes; ++p) {
    int32* const cf = &e.col_first[std::size_t(p) * cols];
    int32* const cl = &e.col_last[std::size_t(p) * cols];
    // Downward: every row's ends, and the first non-blank row of each column.
    int32 open = cols;  // columns still without a non-blank pixel
    for (int32 y0 = 0; y0 < rows; y0 += band) {
      int32 const n = std::min(band, rows - y0);
      auto const pre = view.prerasterize(BBox2i(0, y0, cols, n));
      for (int32 y = y0; y < y0 + n; ++y) {
        auto const r = pre.row(y, p);
        int32 first = 0, last = cols - 1;
        while (first < cols && edge_blank(r[first], value)) ++first;
        while (last >= first && edge_blank(r[last], value)) --last;
        e.row_first[std::size_t(p) * rows + y] = first;
        e.row_last[std::size_t(p) * rows + y] = first < cols ? last : cols;
        if (open == 0 || first == cols) continue;
        for (int32 x = first; x <= last; ++x)
          if (cf[x] == rows && !edge_blank(r[x], value)) {
            cf[x] = y;
            --open;
          }
      }
    }
    // Upward, for the last non-blank row of each column, stopping once every column has
    // one (a column with none keeps col_first == rows and is all blank).
    open = 0;
    for (int32 x = 0; x < cols; ++x) open += cf[x] < rows;
    for (int32 y1 = rows; y1 > 0 && open > 0; y1 -= band) {
      int32 const n = std::min(band, y1);
      auto const pre = view.prerasterize(BBox2i(0, y1 - n, cols, n));
      for (int32 y = y1 - 1; y >= y1 - n && open > 0; --y) {
        auto const r = pre.row(y, p);
        for (int32 x = 0; x < cols; ++x)
          if (cl[x] == -1 && cf[x] <= y && !edge_blank(r[x], value)) {
            cl[x] = y;
            --open;
          }
      }
    }
    for (int32 x = 0; x < cols; ++x)
      if (cl[x] == -1) cl[x] = rows;
  }
  return e;
}

/// The extents of one EdgeMaskView, found on first use and shared by its copies.
struct EdgeMaskState {
  std::once_flag once;
  EdgeMaskExtents extents;
};

} // namespace detail

/// What EdgeMaskView::prerasterize returns: the child over the tile, and the extents.
template <class ChildT, class U> class EdgeMaskTileView : public ImageViewBase<EdgeMaskTileView<ChildT, U>> {
public:
  using pixel_type = PixelMask<U>;
  using result_type = pixel_type;

  EdgeMaskTileView(ChildT child, std::shared_ptr<detail::EdgeMaskState const> state, int32 planes)
      : m_child(std::move(child)), m_state(std::move(state)), m_planes(planes) {}

  int32 cols() const { return m_state->extents.cols; }
  int32 rows() const { return m_state->extents.rows; }
  int32 planes() const { return m_planes; }
  result_type operator()(int32 x, int32 y, int32 p = 0) const {
    auto const px = m_child(x, y, p);
    return PixelMask<U>::with_validity(detail::unmask(px), is_valid(px) && m_state->extents.keeps(x, y, p));
  }
  EdgeMaskTileView const& prerasterize(BBox2i const&) const { return *this; }

private:
  ChildT m_child;
  std::shared_ptr<detail::EdgeMaskState const> m_state;
  int32 m_planes;
};

/// edge_mask's view. A pixel is blank when it is invalid or equals value. Four scans run
/// inward from the image's borders, in each row from the left and from the right and in
/// each column from the top and from the bottom; each turns invalid the blank pixels it
/// crosses and the first non-blank pixel it meets, where it stops. A row or column with no
/// non-blank pixel becomes all invalid. Every other pixel keeps its validity (invalid input
/// pixels stay invalid).
///
/// Where the scans stop is found once, on the view's first read, by one pass over the
/// child in bands of rows (and a partial upward pass); copies of the view share it. Like a
/// cache, it does not see later changes to the child's pixels: make a new edge_mask then.
template <class ViewT> class EdgeMaskView : public ImageViewBase<EdgeMaskView<ViewT>> {
  using U = detail::view_unmasked_t<ViewT>;

public:
  using pixel_type = PixelMask<U>;
  using result_type = pixel_type;
  using prerasterize_type = EdgeMaskTileView<prerasterize_t<ViewT>, U>;

  EdgeMaskView(ViewT view, U value)
      : m_view(std::move(view)), m_value(value), m_state(std::make_shared<detail::EdgeMaskState>()) {}

  int32 cols() const { return m_view.cols(); }
  int32 rows() const { return m_view.rows(); }
  int32 planes() const { return m_view.planes(); }
  result_type operator()(int32 x, int32 y, int32 p = 0) const {
    auto const px = m_view(x, y, p);
    return PixelMask<U>::with_validity(detail::unmask(px), is_valid(px) && extents().keeps(x, y, p));
  }

  prerasterize_type prerasterize(BBox2i const& bbox) const {
    extents();
    return prerasterize_type(m_view.prerasterize(bbox), m_state, planes());
  }

  /// The child region output region `out` reads (ViewTraits.h): all of the child. Pixel
  /// (x, y) depends on the scans of row y and of column x, which reach the image's four
  /// borders. (Once the scans' ends are known, on first use, a tile reads only the child's
  /// pixels under it.)
  BBox2i source_bbox(BBox2i const& out) const {
    if (out.empty()) return BBox2i();
    return BBox2i(0, 0, m_view.cols(), m_view.rows());
  }

  /// Reads its child at other positions than the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_view, dest)); }
  ViewT const& child() const { return m_view; }

private:
  detail::EdgeMaskExtents const& extents() const {
    std::call_once(m_state->once, [this] { m_state->extents = detail::find_edge_mask_extents(m_view, m_value); });
    return m_state->extents;
  }
  ViewT m_view;
  U m_value;
  std::shared_ptr<detail::EdgeMaskState> m_state;
};

/// Lazy view marking as invalid the pixels equal to value (default zero; a scalar stands for
/// every channel) that reach the image's border through such pixels along their row or
/// their column, and the first pixel of the data each such run meets: rows are scanned
/// inward from both ends and columns from the top and bottom, up to and including the first
/// pixel that differs from value. The no-data border of a rotated or map-projected image is
/// masked this way, with the data's outermost pixels (often blended with the border), while
/// zero pixels inside the data stay valid. See EdgeMaskView for the precise rule.
template <ImageViewConcept V, class T> EdgeMaskView<V> edge_mask(V const& view, T const& value) {
  return EdgeMaskView<V>(view, detail::broadcast_pixel<detail::view_unmasked_t<V>>(value));
}
template <ImageViewConcept V> EdgeMaskView<V> edge_mask(V const& view) {
  return EdgeMaskView<V>(view, detail::view_unmasked_t<V>());
}

} // namespace vw

#endif // VW_IMAGE_MASK_VIEWS_H
