// The math functions of table 4.4 (and abs, min, max) applied per channel to pixels:
// sin(PixelRGB<float>) is PixelRGB<float> computed with std::sin(float); integer channels
// promote to double as in C++ (sin(PixelGray<uint8>) is PixelGray<double>). Binary functions
// take (pixel, pixel) of one family, (pixel, scalar) or (scalar, pixel). Masked pixels work
// too (the result is valid iff the operands are).
//
// The functions are templates in namespace vw constrained to compound pixels (found by ADL);
// the std:: overloads for plain numbers are brought into vw with using-declarations, so
// `vw::sin(0.5)` and unqualified `sin(x)` inside namespace vw keep working for scalars.
#ifndef VW_IMAGE_PIXEL_MATH_H
#define VW_IMAGE_PIXEL_MATH_H

#include <vw/Image/PixelApply.h>
#include <vw/Image/PixelTypeInfo.h>

#include <cmath>
#include <cstdlib>
#include <type_traits>

namespace vw {
namespace detail {
/// A unary pixel math function applies to compound pixels (plain numbers use std::).
template <class P>
concept MathPixel = IsCompound_v<P>;
/// A binary one needs a compound operand, and the other of its family or a scalar.
template <class A, class B>
concept MathPixelPair = (IsCompound_v<A> || IsCompound_v<B>) && ChannelwiseCompatible<A, B> &&
                        (IsCompound_v<A> || Scalar<A>) && (IsCompound_v<B> || Scalar<B>);
} // namespace detail


using std::sin;
template <detail::MathPixel P> auto sin(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::sin(c); }, p);
}

using std::cos;
template <detail::MathPixel P> auto cos(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::cos(c); }, p);
}

using std::tan;
template <detail::MathPixel P> auto tan(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::tan(c); }, p);
}

using std::asin;
template <detail::MathPixel P> auto asin(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::asin(c); }, p);
}

using std::acos;
template <detail::MathPixel P> auto acos(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::acos(c); }, p);
}

using std::atan;
template <detail::MathPixel P> auto atan(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::atan(c); }, p);
}

using std::sinh;
template <detail::MathPixel P> auto sinh(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::sinh(c); }, p);
}

using std::cosh;
template <detail::MathPixel P> auto cosh(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::cosh(c); }, p);
}

using std::tanh;
template <detail::MathPixel P> auto tanh(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::tanh(c); }, p);
}

using std::exp;
template <detail::MathPixel P> auto exp(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::exp(c); }, p);
}

using std::log;
template <detail::MathPixel P> auto log(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::log(c); }, p);
}

using std::log10;
template <detail::MathPixel P> auto log10(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::log10(c); }, p);
}

using std::ceil;
template <detail::MathPixel P> auto ceil(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::ceil(c); }, p);
}

using std::floor;
template <detail::MathPixel P> auto floor(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::floor(c); }, p);
}

using std::sqrt;
template <detail::MathPixel P> auto sqrt(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::sqrt(c); }, p);
}

using std::asinh;
template <detail::MathPixel P> auto asinh(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::asinh(c); }, p);
}

using std::acosh;
template <detail::MathPixel P> auto acosh(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::acosh(c); }, p);
}

using std::atanh;
template <detail::MathPixel P> auto atanh(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::atanh(c); }, p);
}

using std::cbrt;
template <detail::MathPixel P> auto cbrt(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::cbrt(c); }, p);
}

using std::exp2;
template <detail::MathPixel P> auto exp2(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::exp2(c); }, p);
}

using std::expm1;
template <detail::MathPixel P> auto expm1(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::expm1(c); }, p);
}

using std::log2;
template <detail::MathPixel P> auto log2(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::log2(c); }, p);
}

using std::log1p;
template <detail::MathPixel P> auto log1p(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::log1p(c); }, p);
}

using std::tgamma;
template <detail::MathPixel P> auto tgamma(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::tgamma(c); }, p);
}

using std::lgamma;
template <detail::MathPixel P> auto lgamma(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::lgamma(c); }, p);
}

using std::round;
template <detail::MathPixel P> auto round(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::round(c); }, p);
}

using std::trunc;
template <detail::MathPixel P> auto trunc(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return std::trunc(c); }, p);
}

using std::atan2;
template <class A, class B>
  requires detail::MathPixelPair<A, B>
auto atan2(A const& a, B const& b) {
  return apply_per_pixel_channel(
      [](auto const& x, auto const& y) { return std::atan2(x, y); }, a, b);
}

using std::pow;
template <class A, class B>
  requires detail::MathPixelPair<A, B>
auto pow(A const& a, B const& b) {
  return apply_per_pixel_channel(
      [](auto const& x, auto const& y) { return std::pow(x, y); }, a, b);
}

using std::hypot;
template <class A, class B>
  requires detail::MathPixelPair<A, B>
auto hypot(A const& a, B const& b) {
  return apply_per_pixel_channel(
      [](auto const& x, auto const& y) { return std::hypot(x, y); }, a, b);
}

using std::copysign;
template <class A, class B>
  requires detail::MathPixelPair<A, B>
auto copysign(A const& a, B const& b) {
  return apply_per_pixel_channel(
      [](auto const& x, auto const& y) { return std::copysign(x, y); }, a, b);
}

using std::fdim;
template <class A, class B>
  requires detail::MathPixelPair<A, B>
auto fdim(A const& a, B const& b) {
  return apply_per_pixel_channel(
      [](auto const& x, auto const& y) { return std::fdim(x, y); }, a, b);
}

using std::abs;
/// |c| per channel; unsigned channels are returned unchanged, complex ones give their modulus.
template <detail::MathPixel P> auto abs(P const& p) {
  return apply_per_pixel_channel(
      [](auto const& c) {
        if constexpr (std::is_unsigned_v<std::remove_cvref_t<decltype(c)>>) return c;
        else return std::abs(c);
      },
      p);
}

/// The smaller channel, in the common type of the two channel types.
template <class A, class B>
  requires detail::MathPixelPair<A, B>
auto min(A const& a, B const& b) {
  return apply_per_pixel_channel(
      [](auto const& x, auto const& y) {
        using R = std::common_type_t<std::remove_cvref_t<decltype(x)>,
                                     std::remove_cvref_t<decltype(y)>>;
        return y < x ? static_cast<R>(y) : static_cast<R>(x);
      },
      a, b);
}
/// The larger channel, in the common type of the two channel types.
template <class A, class B>
  requires detail::MathPixelPair<A, B>
auto max(A const& a, B const& b) {
  return apply_per_pixel_channel(
      [](auto const& x, auto const& y) {
        using R = std::common_type_t<std::remove_cvref_t<decltype(x)>,
                                     std::remove_cvref_t<decltype(y)>>;
        return x < y ? static_cast<R>(y) : static_cast<R>(x);
      },
      a, b);
}

} // namespace vw

#endif // VW_IMAGE_PIXEL_MATH_H
