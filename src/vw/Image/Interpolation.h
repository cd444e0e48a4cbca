// Interpolation: pixel values at non-integer positions (table 4.7). Pixel centres are at
// integer coordinates, (0, 0) being the centre of the top-left pixel (as in OpenCV).
//
//   auto smooth = interpolate(image, BicubicInterpolation(), ZeroEdgeExtension());
//   PixelRGB<float> v = smooth(10.25, 3.5);      // any position, inside or outside
//
//   NearestPixelInterpolation  the pixel whose centre is nearest (halves round up)
//   BilinearInterpolation      the 2x2 pixels around the position, weighted linearly
//   BicubicInterpolation       the 4x4 pixels around it, Keys' cubic convolution kernel with
//                              a = -0.75 (OpenCV's INTER_CUBIC; a = -0.5 is Catmull-Rom)
//
// Values are computed in floating point (float, or double for double channels) and
// converted back to the channel type, rounded and saturated for integer channels.
#ifndef VW_IMAGE_INTERPOLATION_H
#define VW_IMAGE_INTERPOLATION_H

#include <vw/Image/EdgeExtension.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/PixelApply.h>
#include <vw/Image/PixelTypes.h>

#include <cmath>
#include <limits>
#include <type_traits>

namespace vw {

/// The pixels a mode reads around floor(x): from floor(x) - pixel_buffer + 1 ... to
/// floor(x) + pixel_buffer (nearest: the pixel itself).
struct NearestPixelInterpolation { static constexpr int32 pixel_buffer = 1; };
struct BilinearInterpolation { static constexpr int32 pixel_buffer = 1; };
struct BicubicInterpolation {
  static constexpr int32 pixel_buffer = 2;
  static constexpr double a = -0.75;
  /// The four weights of pixels floor(x) - 1 .. floor(x) + 2 for fraction t = x - floor(x).
  template <class T> static constexpr void weights(T t, T w[4]) {
    T const A = T(a);
    w[0] = ((A * (t + 1) - 5 * A) * (t + 1) + 8 * A) * (t + 1) - 4 * A;
    w[1] = ((A + 2) * t - (A + 3)) * t * t + 1;
    w[2] = ((A + 2) * (1 - t) - (A + 3)) * (1 - t) * (1 - t) + 1;
    w[3] = 1 - w[0] - w[1] - w[2];
  }
};

template <class T>
concept InterpolationMode = requires { { T::pixel_buffer } -> std::convertible_to<int32>; };

namespace detail {

/// The floating type interpolation of a channel type computes in.
template <class Ch> using InterpolationFloat_t = std::conditional_t<std::is_same_v<Ch, double>, double, float>;

template <class Ch, class F> constexpr Ch round_channel(F v) {
  if constexpr (std::is_floating_point_v<Ch>) {
    return Ch(v);
  } else {
    F const r = std::floor(v + F(0.5));
    if (!(r > F(std::numeric_limits<Ch>::lowest()))) return std::numeric_limits<Ch>::lowest();
    if (!(r < F(std::numeric_limits<Ch>::max()))) return std::numeric_limits<Ch>::max();
    return Ch(r);
  }
}

/// Pixel of type P from a floating pixel, each channel rounded as above.
template <class P, class FP> constexpr P round_pixel(FP const& v) {
  using Ch = PixelChannelType_t<P>;
  if constexpr (std::is_floating_point_v<Ch>) return P(pixel_channel_cast<Ch>(v));
  else return P(apply_per_pixel_channel([](auto c) { return round_channel<Ch>(c); }, v));
}

} // namespace detail

/// The value of `view` (which must be readable at every pixel the mode reads: an
/// edge-extended view, or positions far enough inside) at (x, y) in plane p.
template <InterpolationMode InterpT, class ViewT>
typename ViewT::pixel_type interpolate_at(ViewT const& view, double x, double y, int32 p, InterpT) {
  using P = typename ViewT::pixel_type;
  using F = detail::InterpolationFloat_t<PixelChannelType_t<P>>;
  using FP = PixelChannelCast_t<P, F>;
  if constexpr (std::is_same_v<InterpT, NearestPixelInterpolation>) {
    return view(int32(std::floor(x + 0.5)), int32(std::floor(y + 0.5)), p);
  } else if constexpr (std::is_same_v<InterpT, BilinearInterpolation>) {
    double const fx = std::floor(x), fy = std::floor(y);
    int32 const x0 = int32(fx), y0 = int32(fy);
    F const tx = F(x - fx), ty = F(y - fy);
    auto const r0 = view.row(y0, p);
    auto const r1 = view.row(y0 + 1, p);
    FP const top = FP(pixel_channel_cast<F>(P(r0[x0]))) * (1 - tx) + FP(pixel_channel_cast<F>(P(r0[x0 + 1]))) * tx;
    FP const bot = FP(pixel_channel_cast<F>(P(r1[x0]))) * (1 - tx) + FP(pixel_channel_cast<F>(P(r1[x0 + 1]))) * tx;
    return detail::round_pixel<P>(FP(top * (1 - ty) + bot * ty));
  } else {
    static_assert(std::is_same_v<InterpT, BicubicInterpolation>, "unknown interpolation mode");
    double const fx = std::floor(x), fy = std::floor(y);
    int32 const x0 = int32(fx), y0 = int32(fy);
    F wx[4], wy[4];
    BicubicInterpolation::weights(F(x - fx), wx);
    BicubicInterpolation::weights(F(y - fy), wy);
    FP sum{};
    for (int32 j = 0; j < 4; ++j) {
      auto const r = view.row(y0 - 1 + j, p);
      FP line{};
      for (int32 i = 0; i < 4; ++i) line = FP(line + FP(pixel_channel_cast<F>(P(r[x0 - 1 + i]))) * wx[i]);
      sum = FP(sum + line * wy[j]);
    }
    return detail::round_pixel<P>(sum);
  }
}

/// A view readable at real-valued positions: view(x, y, p) interpolates. Integer positions
/// read the pixels themselves; as an image (cols() x rows()) it is the child.
template <class ViewT, InterpolationMode InterpT, EdgeExtensionMode EdgeT>
class InterpolationView : public ImageViewBase<InterpolationView<ViewT, InterpT, EdgeT>> {
public:
  using pixel_type = typename ViewT::pixel_type;
  using result_type = pixel_type;
  using prerasterize_type = InterpolationView<BufferView<pixel_type>, InterpT, NoEdgeExtension>;

  explicit InterpolationView(ViewT child) : m_child(std::move(child)), m_extended(m_child) {}

  int32 cols() const { return m_child.cols(); }
  int32 rows() const { return m_child.rows(); }
  int32 planes() const { return m_child.planes(); }

  /// Interpolates at (x, y) whenever either coordinate is floating point, whatever the mix
  /// of argument types (interp(1, 1.5) and interp(1.5f, 2) included).
  template <class X, class Y>
    requires(std::is_arithmetic_v<X> && std::is_arithmetic_v<Y> &&
             (std::is_floating_point_v<X> || std::is_floating_point_v<Y>))
  pixel_type operator()(X x, Y y, int32 p = 0) const {
    return interpolate_at(m_extended, double(x), double(y), p, InterpT());
  }
  pixel_type operator()(int32 x, int32 y, int32 p = 0) const { return m_extended(x, y, p); }
  /// Marks views read at real positions (ImageViewRef forwards real coordinates to them).
  static constexpr bool real_coordinates = true;
  auto row(int32 y, int32 p = 0) const { return m_extended.row(y, p); }

  /// The region of the child that interpolating inside `out` (widened by the mode's
  /// reach) reads, edge-extended, as a buffer the returned view reads without checks.
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    int32 const b = InterpT::pixel_buffer;
    BBox2i const wide(bbox.min().x() - b, bbox.min().y() - b, bbox.width() + 2 * b, bbox.height() + 2 * b);
    return prerasterize_type(m_extended.prerasterize(wide));
  }
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    vw::rasterize(m_extended.prerasterize(bbox), dest, bbox);
  }

  /// The child pixels (child coordinates, after edge extension) that reading this view inside
  /// `out` reads: at its pixels and at every real position out.min() <= (x, y) <= out.max() - 1
  /// (the taps from floor(x) - pixel_buffer + 1 to floor(x) + pixel_buffer; nearest: the
  /// pixels of out). Empty where the extension reads nothing (zero extension outside).
  BBox2i source_bbox(BBox2i const& out) const {
    if (out.empty()) return BBox2i();
    constexpr bool nearest = std::is_same_v<InterpT, NearestPixelInterpolation>;
    constexpr int32 lo = nearest ? 0 : InterpT::pixel_buffer - 1;  // taps before floor(x)
    constexpr int32 hi = nearest ? 0 : InterpT::pixel_buffer;      // after, at x = max - 1
    BBox2i const reach(out.min().x() - lo, out.min().y() - lo, out.width() + lo + hi, out.height() + lo + hi);
    return m_extended.source_bbox(reach);
  }

  /// Reads its child at other positions than the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_child, dest)); }
  ViewT const& child() const { return m_child; }

private:
  ViewT m_child;
  EdgeExtensionView<ViewT, EdgeT> m_extended;
};

/// `view` readable at real-valued positions with `interp`, extended beyond its edges by
/// `edge` (constant extension when not given).
template <ImageViewConcept V, InterpolationMode InterpT, EdgeExtensionMode EdgeT>
InterpolationView<V, InterpT, EdgeT> interpolate(V const& view, InterpT, EdgeT) {
  return InterpolationView<V, InterpT, EdgeT>(view);
}
template <ImageViewConcept V, InterpolationMode InterpT>
InterpolationView<V, InterpT, ConstantEdgeExtension> interpolate(V const& view, InterpT) {
  return InterpolationView<V, InterpT, ConstantEdgeExtension>(view);
}
/// Bilinear, constant edge extension.
template <ImageViewConcept V> InterpolationView<V, BilinearInterpolation, ConstantEdgeExtension> interpolate(V const& view) {
  return InterpolationView<V, BilinearInterpolation, ConstantEdgeExtension>(view);
}

} // namespace vw

#endif // VW_IMAGE_INTERPOLATION_H
