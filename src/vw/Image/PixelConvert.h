// Pixel conversions (section 3.1.2): convert_pixel / pixel_cast between color families and
// channel types, and the rescaling casts pixel_channel_cast_rescale / pixel_cast_rescale.
//
// Rules, in the destination's channel type T (the channels are static_cast to T first):
//  - alpha is premultiplied: dropping it drops the channel (compositing onto black); adding
//    it gives an opaque pixel (ChannelRange<T>::max());
//  - RGB -> gray is 0.299 R + 0.587 G + 0.114 B, as OpenCV's cvtColor: uint8 and uint16 use
//    OpenCV 4's 15-bit fixed-point weights (9798, 19235, 3735) with rounding, other integers
//    round to nearest; gray -> RGB replicates;
//  - HSV: h is a fraction of a full turn times the channel maximum; s and v in the range;
//  - XYZ: CIE 1931 from linear RGB with sRGB primaries and D65 white (matrix below);
//  - HSV, XYZ and gray convert to each other through RGB;
//  - integer results round to nearest and saturate; masks convert their child and keep
//    their validity; a scalar converts like PixelGray.
// Without rescaling, converting between integer and floating channels keeps the numbers
// (uint8 255 becomes 255.0f); use pixel_cast_rescale to map 0..255 to 0..1.
#ifndef VW_IMAGE_PIXEL_CONVERT_H
#define VW_IMAGE_PIXEL_CONVERT_H

#include <vw/Image/PixelApply.h>
#include <vw/Image/PixelColor.h>
#include <vw/Image/PixelTypeInfo.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace vw {

/// Linear sRGB (D65) to CIE 1931 XYZ, from IEC 61966-2-1:1999 (sRGB), section 5.2, as
/// rounded to four decimals there; row i gives X, Y, Z. Its inverse is computed below.
inline constexpr double kLinearSRGBToXYZ[3][3] = {{0.4124, 0.3576, 0.1805},
                                                   {0.2126, 0.7152, 0.0722},
                                                   {0.0193, 0.1192, 0.9505}};

namespace detail {

constexpr auto invert3x3(double const (&m)[3][3]) {
  struct M {
    double v[3][3];
  } r{};
  double const det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      int const r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
      r.v[i][j] = (m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]) / det;
    }
  return r;
}

} // namespace detail

/// CIE 1931 XYZ to linear sRGB: the exact inverse of kLinearSRGBToXYZ (it agrees with the
/// standard's published four-decimal inverse, 3.2406 -1.5372 -0.4986 ..., to about 1e-4).
inline constexpr auto kXYZToLinearSRGB = detail::invert3x3(kLinearSRGBToXYZ);

namespace detail {

/// The floating type color arithmetic on channel type T is done in.
template <class T>
using ColorWorkType =
    std::conditional_t<std::is_same_v<T, float> ||
                           (std::is_integral_v<T> && sizeof(T) <= 2),
                       float,
                       std::conditional_t<std::is_same_v<T, long double>, long double, double>>;

/// w rounded to nearest (halves away from zero) and saturated to T's representable range.
template <class T, class W> constexpr T round_saturate(W w) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(w);
  } else {
    if (!(w > static_cast<W>(std::numeric_limits<T>::lowest())))
      return std::numeric_limits<T>::lowest();
    if (w >= static_cast<W>(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
    return static_cast<T>(w < 0 ? w - W(0.5) : w + W(0.5));
  }
}

/// Channel value c as a fraction of the channel range.
template <class T, class W = ColorWorkType<T>> constexpr W to_unit(T c) {
  if constexpr (std::is_floating_point_v<T>) return static_cast<W>(c);
  else return static_cast<W>(c) / static_cast<W>(ChannelRange<T>::max());
}
/// A fraction of the channel range as a channel value.
template <class T, class W> constexpr T from_unit(W u) {
  if constexpr (std::is_floating_point_v<T>) return static_cast<T>(u);
  else return round_saturate<T>(u * static_cast<W>(ChannelRange<T>::max()));
}

template <class T> constexpr T rgb_to_gray(T r, T g, T b) {
  if constexpr (std::is_same_v<T, uint8> || std::is_same_v<T, uint16>) {
    uint32_t const sum = uint32_t(r) * 9798u + uint32_t(g) * 19235u + uint32_t(b) * 3735u;
    return static_cast<T>((sum + (1u << 14)) >> 15);
  } else if constexpr (std::is_floating_point_v<T>) {
    using W = ColorWorkType<T>;
    return static_cast<T>(W(0.299) * r + W(0.587) * g + W(0.114) * b);
  } else if constexpr (std::is_integral_v<T>) {
    return round_saturate<T>(0.299 * double(r) + 0.587 * double(g) + 0.114 * double(b));
  } else {
    return static_cast<T>(0.299 * r + 0.587 * g + 0.114 * b);
  }
}

template <class T> constexpr PixelHSV<T> rgb_to_hsv(PixelRGB<T> const& p) {
  using W = ColorWorkType<T>;
  W const r = to_unit(p.r()), g = to_unit(p.g()), b = to_unit(p.b());
  W const mx = std::max(r, std::max(g, b)), mn = std::min(r, std::min(g, b));
  W const d = mx - mn;
  W h = 0;
  if (d > 0) {
    if (mx == r) h = (g - b) / d;
    else if (mx == g) h = (b - r) / d + W(2);
    else h = (r - g) / d + W(4);
    h /= W(6);
    if (h < 0) h += W(1);
  }
  W const s = mx > 0 ? d / mx : W(0);
  return PixelHSV<T>(from_unit<T>(h), from_unit<T>(s), from_unit<T>(mx));
}

template <class T> constexpr PixelRGB<T> hsv_to_rgb(PixelHSV<T> const& p) {
  using W = ColorWorkType<T>;
  W h = to_unit(p.h()), s = to_unit(p.s()), v = to_unit(p.v());
  h -= std::floor(h);  // a whole turn is hue 0
  W const h6 = h * W(6);
  W const sector = std::floor(h6);
  W const f = h6 - sector;
  W const lo = v * (W(1) - s), fall = v * (W(1) - s * f), rise = v * (W(1) - s * (W(1) - f));
  W r, g, b;
  switch (int(sector) % 6) {
    case 0: r = v; g = rise; b = lo; break;
    case 1: r = fall; g = v; b = lo; break;
    case 2: r = lo; g = v; b = rise; break;
    case 3: r = lo; g = fall; b = v; break;
    case 4: r = rise; g = lo; b = v; break;
    default: r = v; g = lo; b = fall; break;
  }
  return PixelRGB<T>(from_unit<T>(r), from_unit<T>(g), from_unit<T>(b));
}

template <class OutT, class T, class M> constexpr OutT apply_matrix(M const& m, T const& p) {
  using Ch = PixelChannelType_t<T>;
  using W = ColorWorkType<Ch>;
  W const a = to_unit(p[0]), b = to_unit(p[1]), c = to_unit(p[2]);
  auto row = [&](int i) {
    return from_unit<Ch>(W(m[i][0]) * a + W(m[i][1]) * b + W(m[i][2]) * c);
  };
  return OutT(row(0), row(1), row(2));
}

template <class T> constexpr PixelXYZ<T> rgb_to_xyz(PixelRGB<T> const& p) {
  return apply_matrix<PixelXYZ<T>>(kLinearSRGBToXYZ, p);
}
template <class T> constexpr PixelRGB<T> xyz_to_rgb(PixelXYZ<T> const& p) {
  return apply_matrix<PixelRGB<T>>(kXYZToLinearSRGB.v, p);
}

template <template <class> class Fam, class P> inline constexpr bool IsFamily_v = false;
template <template <class> class Fam, class T> inline constexpr bool IsFamily_v<Fam, Fam<T>> = true;

/// Any color pixel in channel type T as RGB (alpha dropped).
template <class P> constexpr auto to_rgb(P const& p) {
  using T = PixelChannelType_t<P>;
  if constexpr (IsFamily_v<PixelRGB, P>) return p;
  else if constexpr (IsFamily_v<PixelRGBA, P>) return PixelRGB<T>(p.r(), p.g(), p.b());
  else if constexpr (IsFamily_v<PixelGray, P> || IsFamily_v<PixelGrayA, P>)
    return PixelRGB<T>(p.v(), p.v(), p.v());
  else if constexpr (IsFamily_v<PixelHSV, P>) return hsv_to_rgb(p);
  else if constexpr (IsFamily_v<PixelXYZ, P>) return xyz_to_rgb(p);
  else static_assert(IsFamily_v<PixelRGB, P>, "not a color pixel");
}
/// The alpha of a color pixel (opaque when it has none).
template <class P> constexpr auto alpha_of(P const& p) {
  if constexpr (IsFamily_v<PixelRGBA, P> || IsFamily_v<PixelGrayA, P>) return p.a();
  else return ChannelRange<PixelChannelType_t<P>>::max();
}
template <class P> constexpr auto gray_of(P const& p) {
  if constexpr (IsFamily_v<PixelGray, P> || IsFamily_v<PixelGrayA, P>) return p.v();
  else {
    auto const rgb = to_rgb(p);
    return rgb_to_gray(rgb.r(), rgb.g(), rgb.b());
  }
}

/// Between two color families with one channel type.
template <class Dst, class Src> constexpr Dst convert_color(Src const& s) {
  using T = PixelChannelType_t<Dst>;
  static_assert(std::is_same_v<T, PixelChannelType_t<Src>>);
  if constexpr (std::is_same_v<Dst, Src>) return s;
  else if constexpr (IsFamily_v<PixelGray, Dst>) return Dst(gray_of(s));
  else if constexpr (IsFamily_v<PixelGrayA, Dst>) return Dst(gray_of(s), alpha_of(s));
  else if constexpr (IsFamily_v<PixelRGB, Dst>) return to_rgb(s);
  else if constexpr (IsFamily_v<PixelRGBA, Dst>) {
    auto const rgb = to_rgb(s);
    return Dst(rgb.r(), rgb.g(), rgb.b(), alpha_of(s));
  } else if constexpr (IsFamily_v<PixelHSV, Dst>) return rgb_to_hsv(to_rgb(s));
  else if constexpr (IsFamily_v<PixelXYZ, Dst>) return rgb_to_xyz(to_rgb(s));
  else static_assert(IsFamily_v<PixelRGB, Dst>, "not a color pixel");
}

// ---- Rescaling one channel --------------------------------------------------------------

template <class D, class S> constexpr D channel_cast_rescale(S const& c) {
  if constexpr (std::is_same_v<D, S>) {
    return c;
  } else if constexpr (IsComplex_v<D> || IsComplex_v<S>) {
    static_assert(IsComplex_v<D> && IsComplex_v<S>,
                  "rescaling between complex and real channels is not defined");
    using DR = typename D::value_type;
    return D(channel_cast_rescale<DR>(c.real()), channel_cast_rescale<DR>(c.imag()));
  } else if constexpr (std::is_floating_point_v<S> && std::is_floating_point_v<D>) {
    return static_cast<D>(c);
  } else if constexpr (std::is_floating_point_v<D>) {  // integer -> floating
    // float holds 16-bit integers exactly, so one correctly rounded float division suffices.
    using W = std::conditional_t<(std::is_same_v<D, float> && sizeof(S) <= 2), float,
                                 std::conditional_t<(sizeof(S) > 4), long double, double>>;
    return static_cast<D>(static_cast<W>(c) / static_cast<W>(ChannelRange<S>::max()));
  } else if constexpr (std::is_floating_point_v<S>) {  // floating -> integer
    using W = std::conditional_t<(sizeof(D) > 4), long double, double>;
    return round_saturate<D>(static_cast<W>(c) * static_cast<W>(ChannelRange<D>::max()));
  } else {  // integer -> integer, by the ratio of the maxima
    using W = std::conditional_t<(sizeof(S) > 4 || sizeof(D) > 4), long double, double>;
    return round_saturate<D>(static_cast<W>(c) * static_cast<W>(ChannelRange<D>::max()) /
                             static_cast<W>(ChannelRange<S>::max()));
  }
}

} // namespace detail

template <class DstPixelT, class SrcPixelT>
constexpr DstPixelT convert_pixel(SrcPixelT const& src) {
  using DstCh = PixelChannelType_t<DstPixelT>;
  if constexpr (std::is_same_v<DstPixelT, SrcPixelT>) {
    return src;
  } else if constexpr (IsMasked_v<DstPixelT>) {
    using Child = UnmaskedPixelType_t<DstPixelT>;
    return DstPixelT::with_validity(convert_pixel<Child>(detail::unmask(src)),
                                    detail::mask_valid(src));
  } else if constexpr (IsMasked_v<SrcPixelT>) {
    return convert_pixel<DstPixelT>(src.child());
  } else if constexpr (IsSamePixelFamily_v<SrcPixelT, DstPixelT>) {
    return pixel_channel_cast<DstCh>(src);
  } else if constexpr (!IsCompound_v<SrcPixelT>) {
    return convert_pixel<DstPixelT>(PixelGray<SrcPixelT>(src));
  } else if constexpr (!IsCompound_v<DstPixelT>) {
    return convert_pixel<PixelGray<DstPixelT>>(src).v();
  } else {
    static_assert(detail::IsColorPixel_v<SrcPixelT> && detail::IsColorPixel_v<DstPixelT>,
                  "no conversion between these pixel types");
    return detail::convert_color<DstPixelT>(pixel_channel_cast<DstCh>(src));
  }
}

/// The pixel converted to NewPixelT: color space (see the rules above) and channel type,
/// without rescaling the channel values.
template <class NewPixelT, class PixelT> constexpr NewPixelT pixel_cast(PixelT const& p) {
  return convert_pixel<NewPixelT>(p);
}

/// Each channel cast to NewChT and rescaled from its range to NewChT's: uint8 255 -> float
/// 1.0, float 0.5 -> uint8 128 (rounded, saturated), uint8 -> uint16 times 257.
template <class NewChT, class PixelT> constexpr auto pixel_channel_cast_rescale(PixelT const& p) {
  return apply_per_pixel_channel(
      [](auto const& c) { return detail::channel_cast_rescale<NewChT>(c); }, p);
}

/// pixel_cast with the channels rescaled; the color conversion is done in the floating
/// channel type when either side has one.
template <class NewPixelT, class PixelT> constexpr NewPixelT pixel_cast_rescale(PixelT const& p) {
  using NewCh = PixelChannelType_t<NewPixelT>;
  using OldCh = PixelChannelType_t<PixelT>;
  if constexpr (std::is_floating_point_v<NewCh> || !std::is_floating_point_v<OldCh>)
    return convert_pixel<NewPixelT>(pixel_channel_cast_rescale<NewCh>(p));
  else
    return pixel_channel_cast_rescale<NewCh>(
        convert_pixel<PixelChannelCast_t<NewPixelT, OldCh>>(p));
}

} // namespace vw

#endif // VW_IMAGE_PIXEL_CONVERT_H
