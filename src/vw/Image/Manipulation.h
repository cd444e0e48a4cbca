// The simple image manipulation functions of table 3.4.
//
// Top section: new ways of addressing the same pixels, all writable when the argument is.
//   rotate_180 rotate_90_cw rotate_90_ccw flip_vertical flip_horizontal transpose
//   crop(im, x, y, cols, rows) crop(im, bbox) subsample(im, f) subsample(im, xf, yf)
//   select_col select_row select_plane select_channel channels_to_planes
// Over memory with strides (ImageView, StridedView) each returns a StridedView sharing the pixels' owner:
// only strides and an origin change, no pixel is touched (select_channel and
// channels_to_planes give a StridedView of the channel type, as PixelRGB<float> is three
// contiguous floats). Over any other view they return the lazy views of
// ManipulationViews.h, which read the child only over the region they need.
//   crop(big, x, y, small.cols(), small.rows()) = small;   // inset
//   select_channel(rgba, 3) = opaque;                       // set the alpha channel
//   im = flip_vertical(im);                                 // right: through a temporary
// Over memory a crop must lie inside the image (ArgumentErr naming both); a lazy crop may
// extend past the child, which decides what is read there. Assigning a view of the wrong
// size to any of these throws ArgumentErr.
//
// Bottom section: read-only per-pixel views, evaluated when rasterized.
//   pixel_cast<P> pixel_cast_rescale<P> channel_cast<C> channel_cast_rescale<C>
//   planes_to_channels<P> weighted_rgb_to_gray(im) weighted_rgb_to_gray(im, r, g, b)
// weighted_rgb_to_gray maps PixelRGB<T> to PixelGray<T> and PixelRGBA<T> to PixelGrayA<T>
// (alpha kept). Its default weights are 0.299, 0.587, 0.114, as OpenCV's cvtColor. For uint8
// and uint16 it uses OpenCV 4's fixed point, (9798 R + 19235 G + 3735 B + 2^14) >> 15, so the
// result equals cv::cvtColor(..., COLOR_RGB2GRAY) exactly (checked against OpenCV 4.6 on
// random 8- and 16-bit images: no pixel differs; the 14-bit weights 4899/9617/1868 of older
// OpenCV and of pixel_cast differ by one on a few pixels). Given weights use 15-bit fixed
// point too (apportioned to sum to 2^15 when they sum to 1, so the default weights give the
// default result) and saturate; floating point channels compute in the channel type.
#ifndef VW_IMAGE_MANIPULATION_H
#define VW_IMAGE_MANIPULATION_H

#include <vw/Core/Exception.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/ManipulationViews.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/PixelTypes.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>

namespace vw {

/// A view over memory with strides (HasStrides, ViewTraits.h): ImageView or StridedView. The
/// functions below turn it into a StridedView of the same pixels.
template <class V>
concept MemoryView = ImageViewConcept<V> && HasStrides_v<V>;
/// Any other view (a BufferView, which has rows but no strides, included): they return lazy views.
template <class V>
concept LazyViewArg = ImageViewConcept<V> && !HasStrides_v<V>;

namespace detail {

/// The element type of a memory view (its pixel type, const if read-only).
template <class V> using memory_element_t = std::remove_reference_t<typename std::remove_cvref_t<V>::result_type>;

template <class P> std::shared_ptr<void> const& memory_owner(ImageView<P> const& v) { return v.buffer(); }
template <class P> std::shared_ptr<void> const& memory_owner(StridedView<P> const& v) { return v.owner(); }

/// A strided window on the pixels of v starting at pixel (x, y, p) of v.
template <class E, MemoryView V>
StridedView<E> strided_window(V const& v, E* origin, int32 cols, int32 rows, int32 planes,
                              std::ptrdiff_t cs, std::ptrdiff_t rs, std::ptrdiff_t ps) {
  return StridedView<E>(memory_owner(v), origin, cols, rows, planes, cs, rs, ps);
}

/// The memory form of DihedralView<V, Swap, FlipX, FlipY>: new origin and strides.
template <bool Swap, bool FlipX, bool FlipY, MemoryView V> auto dihedral_strided(V const& v) {
  using E = memory_element_t<V>;
  int32 const w = v.cols(), h = v.rows();
  std::ptrdiff_t const cs = v.cstride(), rs = v.rstride();
  E* origin = v.data();
  if (w > 0 && h > 0) origin = &v((FlipX ? w - 1 : 0), (FlipY ? h - 1 : 0), 0);
  std::ptrdiff_t const ucs = FlipX ? -cs : cs;  // a step of u in the source
  std::ptrdiff_t const vrs = FlipY ? -rs : rs;  // a step of v in the source
  return strided_window<E>(v, origin, Swap ? h : w, Swap ? w : h, v.planes(), Swap ? vrs : ucs,
                           Swap ? ucs : vrs, v.pstride());
}

/// True when a pixel is laid out as an array of its channels (so channels are strides).
template <class P>
inline constexpr bool IsChannelArray_v =
    std::is_standard_layout_v<P> &&
    sizeof(P) == PixelNumChannels_v<P> * sizeof(PixelChannelType_t<P>) &&
    alignof(P) == alignof(PixelChannelType_t<P>);

template <class E>
using channel_element_t = std::conditional_t<std::is_const_v<E>, PixelChannelType_t<std::remove_const_t<E>> const,
                                             PixelChannelType_t<std::remove_const_t<E>>>;

inline void check_index(char const* what, int32 index, int32 count) {
  if (index < 0 || index >= count)
    vw_throw(ArgumentErr() << what << " " << index << " is out of range [0, " << count << ")");
}

} // namespace detail

// ---- Rotations, flips, transpose ---------------------------------------------------------

template <MemoryView V> auto rotate_180(V const& im) { return detail::dihedral_strided<false, true, true>(im); }
template <LazyViewArg V> Rotate180View<V> rotate_180(V const& im) { return Rotate180View<V>(im); }

/// Clockwise with (0, 0) at the top left: the result's top row is the image's left column,
/// read bottom to top.
template <MemoryView V> auto rotate_90_cw(V const& im) { return detail::dihedral_strided<true, false, true>(im); }
template <LazyViewArg V> Rotate90CWView<V> rotate_90_cw(V const& im) { return Rotate90CWView<V>(im); }

/// Counter-clockwise: the result's top row is the image's right column, read top to bottom.
template <MemoryView V> auto rotate_90_ccw(V const& im) { return detail::dihedral_strided<true, true, false>(im); }
template <LazyViewArg V> Rotate90CCWView<V> rotate_90_ccw(V const& im) { return Rotate90CCWView<V>(im); }

/// Upside down: row y becomes row rows - 1 - y.
template <MemoryView V> auto flip_vertical(V const& im) { return detail::dihedral_strided<false, false, true>(im); }
template <LazyViewArg V> FlipVerticalView<V> flip_vertical(V const& im) { return FlipVerticalView<V>(im); }

/// Mirrored left to right: column x becomes column cols - 1 - x.
template <MemoryView V> auto flip_horizontal(V const& im) { return detail::dihedral_strided<false, true, false>(im); }
template <LazyViewArg V> FlipHorizontalView<V> flip_horizontal(V const& im) { return FlipHorizontalView<V>(im); }

/// result(x, y) = im(y, x).
template <MemoryView V> auto transpose(V const& im) { return detail::dihedral_strided<true, false, false>(im); }
template <LazyViewArg V> TransposeView<V> transpose(V const& im) { return TransposeView<V>(im); }

// ---- Crop, subsample, rows and columns ---------------------------------------------------

/// The cols x rows window at (x, y); over memory it must lie inside the image.
template <MemoryView V> auto crop(V const& im, int32 x, int32 y, int32 cols, int32 rows) {
  using E = detail::memory_element_t<V>;
  bool const inside = cols >= 0 && rows >= 0 && x >= 0 && y >= 0 &&
                      int64(x) + cols <= im.cols() && int64(y) + rows <= im.rows();
  if (!inside)
    vw_throw(ArgumentErr() << "crop: the bbox " << cols << "x" << rows << " at (" << x << ","
                           << y << ") is not inside the " << im.cols() << "x" << im.rows()
                           << " image in memory");
  E* origin = (cols > 0 && rows > 0) ? &im(x, y, 0) : im.data();
  return detail::strided_window<E>(im, origin, cols, rows, im.planes(), im.cstride(),
                                   im.rstride(), im.pstride());
}
template <LazyViewArg V> CropView<V> crop(V const& im, int32 x, int32 y, int32 cols, int32 rows) {
  return CropView<V>(im, x, y, cols, rows);
}
template <ImageViewConcept V> auto crop(V const& im, BBox2i const& bbox) {
  if (bbox.empty()) return crop(im, 0, 0, 0, 0);
  return crop(im, bbox.min().x(), bbox.min().y(), bbox.width(), bbox.height());
}

namespace detail {
/// The pixel window crop() shows for a box of any element type. Integer boxes are taken as
/// they are. A real box is rounded outward, floor of min and ceil of max, the latter being
/// the window's excluded end; so an integer box converted to real crops the same pixels,
/// and the real box compute_transformed_bbox's pixels convert to (section 4.4.3) crops
/// them all. A real side of zero length still shows its one pixel.
template <class T> BBox2i crop_window(BBox<T, 2> const& bbox) {
  if (bbox.empty()) return BBox2i(0, 0, 0, 0);
  if constexpr (std::is_integral_v<T>) {
    return BBox2i(Vector2i(int32(bbox.min().x()), int32(bbox.min().y())),
                  Vector2i(int32(bbox.max().x()), int32(bbox.max().y())));
  } else {
    Vector2i lo, hi;
    for (std::size_t i = 0; i < 2; ++i) {
      double const a = std::floor(double(bbox.min()(i))), b = std::ceil(double(bbox.max()(i)));
      if (!(a >= std::numeric_limits<int32>::lowest() && b <= std::numeric_limits<int32>::max()))
        vw_throw(ArgumentErr() << "crop: the box " << bbox << " does not fit integer pixel coordinates");
      lo(i) = int32(a);
      hi(i) = b > a ? int32(b) : int32(a) + 1;
    }
    return BBox2i(lo, hi);
  }
}
} // namespace detail

/// crop(im, box) for a box of any element type (BBox2f, BBox2, BBox<int64, 2>): see
/// detail::crop_window for how a real box is rounded.
template <ImageViewConcept V, class T>
  requires(!std::is_same_v<T, int32>)
auto crop(V const& im, BBox<T, 2> const& bbox) {
  return crop(im, detail::crop_window(bbox));
}

/// Every xfac-th column of every yfac-th row, starting at (0, 0): the result is
/// ceil(cols / xfac) x ceil(rows / yfac). Factors below 1 throw ArgumentErr.
template <MemoryView V> auto subsample(V const& im, int32 xfac, int32 yfac) {
  using E = detail::memory_element_t<V>;
  if (xfac < 1 || yfac < 1)
    vw_throw(ArgumentErr() << "subsample: factors must be at least 1, not " << xfac << " and "
                           << yfac);
  return detail::strided_window<E>(im, im.data(), (im.cols() + xfac - 1) / xfac,
                                   (im.rows() + yfac - 1) / yfac, im.planes(),
                                   im.cstride() * xfac, im.rstride() * yfac, im.pstride());
}
template <LazyViewArg V> SubsampleView<V> subsample(V const& im, int32 xfac, int32 yfac) {
  return SubsampleView<V>(im, xfac, yfac);
}
template <ImageViewConcept V> auto subsample(V const& im, int32 factor) {
  return subsample(im, factor, factor);
}

/// Column col as a 1 x rows view.
template <ImageViewConcept V> auto select_col(V const& im, int32 col) {
  if constexpr (MemoryView<V>) detail::check_index("select_col: column", col, im.cols());
  return crop(im, col, 0, 1, im.rows());
}
/// Row row as a cols x 1 view.
template <ImageViewConcept V> auto select_row(V const& im, int32 row) {
  if constexpr (MemoryView<V>) detail::check_index("select_row: row", row, im.rows());
  return crop(im, 0, row, im.cols(), 1);
}

// ---- Planes and channels -----------------------------------------------------------------

/// Plane `plane` as a one-plane view (ArgumentErr if there is no such plane).
template <MemoryView V> auto select_plane(V const& im, int32 plane) {
  using E = detail::memory_element_t<V>;
  detail::check_index("select_plane: plane", plane, im.planes());
  return detail::strided_window<E>(im, &im(0, 0, plane), im.cols(), im.rows(), 1, im.cstride(),
                                   im.rstride(), im.pstride());
}
template <LazyViewArg V> SelectPlaneView<V> select_plane(V const& im, int32 plane) {
  detail::check_index("select_plane: plane", plane, im.planes());
  return SelectPlaneView<V>(im, plane);
}

/// Channel `channel` of every pixel, as an image of the channel type (for a one-channel
/// pixel, channel 0 is the pixel itself).
template <MemoryView V> auto select_channel(V const& im, int32 channel) {
  using E = detail::memory_element_t<V>;
  using P = std::remove_const_t<E>;
  constexpr auto N = std::ptrdiff_t(PixelNumChannels_v<P>);
  detail::check_index("select_channel: channel", channel, int32(N));
  if constexpr (detail::IsChannelArray_v<P>) {
    using C = detail::channel_element_t<E>;
    C* origin = reinterpret_cast<C*>(im.data()) + channel;
    return detail::strided_window<C>(im, origin, im.cols(), im.rows(), im.planes(),
                                     im.cstride() * N, im.rstride() * N, im.pstride() * N);
  } else {
    // Pixels that are not arrays of channels (masked pixels): a lazy view over the memory.
    return SelectChannelView<StridedView<E>>(StridedView<E>(im), channel);
  }
}
template <LazyViewArg V> SelectChannelView<V> select_channel(V const& im, int32 channel) {
  detail::check_index("select_channel: channel", channel,
                      int32(PixelNumChannels_v<std::remove_cvref_t<view_pixel_t<V>>>));
  return SelectChannelView<V>(im, channel);
}

/// The N channels of each plane as N planes of the channel type: plane p * N + c holds
/// channel c of plane p. Over memory the image must have one plane (the planes of a
/// multi-plane image are not one stride apart), else ArgumentErr.
template <MemoryView V> auto channels_to_planes(V const& im) {
  using E = detail::memory_element_t<V>;
  using P = std::remove_const_t<E>;
  constexpr auto N = std::ptrdiff_t(PixelNumChannels_v<P>);
  if constexpr (detail::IsChannelArray_v<P>) {
    using C = detail::channel_element_t<E>;
    if (im.planes() != 1)
      vw_throw(ArgumentErr() << "channels_to_planes: an image in memory must have one plane, not "
                             << im.planes());
    return detail::strided_window<C>(im, reinterpret_cast<C*>(im.data()), im.cols(), im.rows(),
                                     int32(N), im.cstride() * N, im.rstride() * N, 1);
  } else {
    return ChannelsToPlanesView<StridedView<E>>(StridedView<E>(im));
  }
}
template <LazyViewArg V> ChannelsToPlanesView<V> channels_to_planes(V const& im) {
  return ChannelsToPlanesView<V>(im);
}

// ---- Casts (read-only per-pixel views) ---------------------------------------------------

/// The functors of the per-pixel views below.
template <class NewPixelT> struct PixelCastFunctor {
  template <class P> constexpr NewPixelT operator()(P const& p) const { return pixel_cast<NewPixelT>(p); }
};
template <class NewPixelT> struct PixelCastRescaleFunctor {
  template <class P> constexpr NewPixelT operator()(P const& p) const {
    return pixel_cast_rescale<NewPixelT>(p);
  }
};
template <class NewChT> struct ChannelCastFunctor {
  template <class P> constexpr auto operator()(P const& p) const { return pixel_channel_cast<NewChT>(p); }
};
template <class NewChT> struct ChannelCastRescaleFunctor {
  template <class P> constexpr auto operator()(P const& p) const {
    return pixel_channel_cast_rescale<NewChT>(p);
  }
};

/// The image with its pixels converted to NewPixelT (color space and channel type, values
/// not rescaled; see pixel_cast of PixelConvert.h).
template <class NewPixelT, ImageViewConcept V> auto pixel_cast(V const& im) {
  return UnaryPerPixelView<V, PixelCastFunctor<NewPixelT>>(im);
}
/// As pixel_cast, with channel values rescaled between the channel ranges (uint8 255 -> 1.0f).
template <class NewPixelT, ImageViewConcept V> auto pixel_cast_rescale(V const& im) {
  return UnaryPerPixelView<V, PixelCastRescaleFunctor<NewPixelT>>(im);
}
/// The same pixel family with channel type NewChT (values static_cast).
template <class NewChT, ImageViewConcept V> auto channel_cast(V const& im) {
  return UnaryPerPixelView<V, ChannelCastFunctor<NewChT>>(im);
}
/// The same pixel family with channel type NewChT, values rescaled between the ranges.
template <class NewChT, ImageViewConcept V> auto channel_cast_rescale(V const& im) {
  return UnaryPerPixelView<V, ChannelCastRescaleFunctor<NewChT>>(im);
}

/// An image of N planes (of one-channel pixels) as one plane of N-channel PixelT pixels:
/// channel c is plane c. ArgumentErr unless the image has N planes.
template <class PixelT, ImageViewConcept V> PlanesToChannelsView<V, PixelT> planes_to_channels(V const& im) {
  return PlanesToChannelsView<V, PixelT>(im);
}

// ---- RGB to gray -------------------------------------------------------------------------

namespace detail {

template <class P> struct GrayOf;
template <class T> struct GrayOf<PixelRGB<T>> { using type = PixelGray<T>; };
template <class T> struct GrayOf<PixelRGBA<T>> { using type = PixelGrayA<T>; };

template <class T>
inline constexpr bool IsFixedPointGray_v = std::is_same_v<T, uint8> || std::is_same_v<T, uint16>;

template <class Gray, class P, class T> constexpr Gray make_gray(P const& p, T v) {
  if constexpr (PixelNumChannels_v<P> == 4) return Gray(v, p[3]);
  else return Gray(v);
}

} // namespace detail

namespace detail {

/// OpenCV 4's 15-bit weights for 8- and 16-bit RGB to gray (its RY15, GY15, BY15): the
/// default weights apportioned to sum to 1 << 15.
inline constexpr uint32 kGrayWeight15[3] = {9798, 19235, 3735};

/// Weights w in 15-bit fixed point. When they sum to 1 the fixed-point weights sum to exactly
/// 1 << 15 (largest remainders get the rounding units), so the default weights give
/// kGrayWeight15 and white stays white.
inline std::array<int32, 3> gray_weights_15(double const (&w)[3]) {
  std::array<int32, 3> fixed{};
  double const sum = w[0] + w[1] + w[2];
  if (std::abs(sum - 1.0) > 1e-9) {
    for (int i = 0; i < 3; ++i)
      fixed[i] = int32(std::llround(std::clamp(w[i], -1e4, 1e4) * 32768.0));
    return fixed;
  }
  double frac[3];
  int32 total = 0;
  for (int i = 0; i < 3; ++i) {
    double const scaled = std::clamp(w[i], -1e4, 1e4) * 32768.0;
    fixed[i] = int32(std::floor(scaled));
    frac[i] = scaled - std::floor(scaled);
    total += fixed[i];
  }
  for (int32 left = 32768 - total; left > 0; --left) {
    int const i = int(std::max_element(frac, frac + 3) - frac);
    ++fixed[i];
    frac[i] = -1.0;
  }
  return fixed;
}

} // namespace detail

/// 0.299 R + 0.587 G + 0.114 B with OpenCV's arithmetic (see the top of this file).
struct RgbToGrayFunctor {
  template <class P> constexpr auto operator()(P const& p) const {
    using T = PixelChannelType_t<P>;
    using Gray = typename detail::GrayOf<P>::type;
    if constexpr (detail::IsFixedPointGray_v<T>) {
      // The weights sum to 1 << 15, so the sum fits 32 bits unsigned and never saturates.
      uint32 const sum = uint32(p[0]) * detail::kGrayWeight15[0] +
                         uint32(p[1]) * detail::kGrayWeight15[1] +
                         uint32(p[2]) * detail::kGrayWeight15[2];
      return detail::make_gray<Gray>(p, T((sum + (1u << 14)) >> 15));
    } else {
      return detail::make_gray<Gray>(p, detail::rgb_to_gray<T>(p[0], p[1], p[2]));
    }
  }
};

/// wr R + wg G + wb B with given weights.
template <class T> class WeightedRgbToGrayFunctor {
public:
  WeightedRgbToGrayFunctor(double r, double g, double b) {
    double const w[3] = {r, g, b};
    if constexpr (detail::IsFixedPointGray_v<T>) m_fixed = detail::gray_weights_15(w);
    for (int i = 0; i < 3; ++i) m_w[i] = W(w[i]);
  }
  template <class P> constexpr auto operator()(P const& p) const {
    using Gray = typename detail::GrayOf<P>::type;
    static_assert(std::is_same_v<PixelChannelType_t<P>, T>);
    if constexpr (std::is_same_v<T, uint8>) {
      // 64 bits: any weight (clamped to 1e4) stays exact.
      int64 const sum = int64(p[0]) * m_fixed[0] + int64(p[1]) * m_fixed[1] +
                        int64(p[2]) * m_fixed[2] + (1 << 14);
      return detail::make_gray<Gray>(p, T(std::clamp<int64>(sum >> 15, 0, 255)));
    } else if constexpr (std::is_same_v<T, uint16>) {
      int64 const sum = int64(p[0]) * m_fixed[0] + int64(p[1]) * m_fixed[1] +
                        int64(p[2]) * m_fixed[2] + (1 << 14);
      return detail::make_gray<Gray>(p, T(std::clamp<int64>(sum >> 15, 0, 65535)));
    } else if constexpr (std::is_integral_v<T>) {
      return detail::make_gray<Gray>(
          p, detail::round_saturate<T>(m_w[0] * W(p[0]) + m_w[1] * W(p[1]) + m_w[2] * W(p[2])));
    } else {
      return detail::make_gray<Gray>(p, T(m_w[0] * p[0] + m_w[1] * p[1] + m_w[2] * p[2]));
    }
  }

private:
  // Floating channels compute in their own type, other integers in double.
  using W = std::conditional_t<std::is_floating_point_v<T>, T, double>;
  std::array<int32, 3> m_fixed{};
  W m_w[3];
};

/// An RGB (or RGBA, alpha kept) image as gray with weights 0.299, 0.587, 0.114.
template <ImageViewConcept V> auto weighted_rgb_to_gray(V const& im) {
  using P = std::remove_cvref_t<view_pixel_t<V>>;
  static_assert(requires { typename detail::GrayOf<P>::type; },
                "weighted_rgb_to_gray needs PixelRGB or PixelRGBA pixels");
  return UnaryPerPixelView<V, RgbToGrayFunctor>(im);
}
/// An RGB (or RGBA) image as gray r R + g G + b B.
template <ImageViewConcept V> auto weighted_rgb_to_gray(V const& im, double r, double g, double b) {
  using P = std::remove_cvref_t<view_pixel_t<V>>;
  static_assert(requires { typename detail::GrayOf<P>::type; },
                "weighted_rgb_to_gray needs PixelRGB or PixelRGBA pixels");
  using F = WeightedRgbToGrayFunctor<PixelChannelType_t<P>>;
  return UnaryPerPixelView<V, F>(im, F(r, g, b));
}

} // namespace vw

#endif // VW_IMAGE_MANIPULATION_H
