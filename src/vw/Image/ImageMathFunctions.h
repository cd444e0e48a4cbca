// The machinery of image math (section 4.2) and its mathematical functions (table 4.4 plus
// abs, min, max, real, imag, conj, square). Include <vw/Image/ImageMath.h>, which adds the
// operators.
//
// Every function is lazy: sin(img) is a UnaryPerPixelView, pow(a, b) a BinaryPerPixelView
// (or a UnaryPerPixelView holding the scalar when one argument is a number or a pixel). The
// work happens when the view is rasterized, in one pass over the rows, with the per-pixel
// function inlined into the rasterizer's row loop.
//
// Pixels are processed per channel through apply_per_pixel_channel (PixelApply.h): the
// channel function is the standard one for the channel type (sin of a float channel is
// std::sin(float), i.e. sinf), so result channel types follow C++ (sin of a uint8 channel is
// double; pow(float, double) is double). Masked pixels stay masked; a result pixel is valid
// iff every masked operand is. Operands must be images of the same size, or an image and a
// scalar or pixel (used for every pixel, like a constant image). Mixing pixel families
// (PixelGray with PixelRGB) is a compile-time error.
#ifndef VW_IMAGE_IMAGE_MATH_FUNCTIONS_H
#define VW_IMAGE_IMAGE_MATH_FUNCTIONS_H

#include <vw/Image/ImageViewBase.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/PixelTypes.h>

#include <cmath>
#include <complex>
#include <concepts>
#include <type_traits>
#include <utility>

namespace vw {
namespace detail {

/// A non-image operand of image math: a scalar or a pixel (never an image, never anything
/// else, so the operators do not hijack unrelated types).
template <class T>
concept ImageMathValue = !ImageViewConcept<T> && PixelType<std::remove_cvref_t<T>>;

/// f applied to each channel of one pixel. SFINAE-friendly: ill-formed pixels drop out.
template <class ChF> struct PerChannel {
  template <class P>
  constexpr auto operator()(P const& p) const -> decltype(apply_per_pixel_channel(ChF{}, p)) {
    return apply_per_pixel_channel(ChF{}, p);
  }
  template <class P1, class P2>
  constexpr auto operator()(P1 const& a, P2 const& b) const
      -> decltype(apply_per_pixel_channel(ChF{}, a, b)) {
    return apply_per_pixel_channel(ChF{}, a, b);
  }
};

/// f(p, value) for a constant second operand, and f(value, p) for a constant first one.
template <class F, class S> struct BindSecond {
  S value;
  [[no_unique_address]] F func;
  template <class P> constexpr auto operator()(P const& p) const -> decltype(func(p, value)) {
    return func(p, value);
  }
};
template <class F, class S> struct BindFirst {
  S value;
  [[no_unique_address]] F func;
  template <class P> constexpr auto operator()(P const& p) const -> decltype(func(value, p)) {
    return func(value, p);
  }
};

template <class F, class A, class B>
inline constexpr bool pixel_op_defined_v = std::is_invocable_v<F const&, A const&, B const&>;

/// The view of f over two operands, at least one of them an image.
template <class F, class A, class B> auto make_binary_view(A const& a, B const& b, F f = F()) {
  if constexpr (ImageViewConcept<A> && ImageViewConcept<B>) {
    static_assert(pixel_op_defined_v<F, view_pixel_t<A>, view_pixel_t<B>>,
                  "image math: the operation is not defined for these two pixel types "
                  "(different pixel families such as PixelGray and PixelRGB do not mix; "
                  "convert one image first)");
    return BinaryPerPixelView<A, B, F>(a, b, std::move(f));
  } else if constexpr (ImageViewConcept<A>) {
    static_assert(pixel_op_defined_v<F, view_pixel_t<A>, B>,
                  "image math: the operation is not defined for this pixel type and value "
                  "(a pixel value must be of the image's pixel family, or a scalar)");
    return UnaryPerPixelView<A, BindSecond<F, B>>(a, BindSecond<F, B>{b, std::move(f)});
  } else {
    static_assert(pixel_op_defined_v<F, A, view_pixel_t<B>>,
                  "image math: the operation is not defined for this value and pixel type "
                  "(a pixel value must be of the image's pixel family, or a scalar)");
    return UnaryPerPixelView<B, BindFirst<F, A>>(b, BindFirst<F, A>{a, std::move(f)});
  }
}

template <class F, class V> auto make_unary_view(V const& v, F f = F()) {
  static_assert(std::is_invocable_v<F const&, view_pixel_t<V> const&>,
                "image math: the function is not defined for this pixel type");
  return UnaryPerPixelView<V, F>(v, std::move(f));
}

// ---- Channel functions --------------------------------------------------------------

#define VW_IMAGE_MATH_CHANNEL1(Name, expr)                                                    \
  struct Name##Channel {                                                                      \
    template <class C> constexpr auto operator()(C const& c) const -> decltype(expr) {        \
      return expr;                                                                            \
    }                                                                                         \
  };
#define VW_IMAGE_MATH_CHANNEL2(Name, expr)                                                    \
  struct Name##Channel {                                                                      \
    template <class X, class Y>                                                               \
    constexpr auto operator()(X const& x, Y const& y) const -> decltype(expr) {               \
      return expr;                                                                            \
    }                                                                                         \
  };

VW_IMAGE_MATH_CHANNEL1(Sin, std::sin(c))
VW_IMAGE_MATH_CHANNEL1(Cos, std::cos(c))
VW_IMAGE_MATH_CHANNEL1(Tan, std::tan(c))
VW_IMAGE_MATH_CHANNEL1(Asin, std::asin(c))
VW_IMAGE_MATH_CHANNEL1(Acos, std::acos(c))
VW_IMAGE_MATH_CHANNEL1(Atan, std::atan(c))
VW_IMAGE_MATH_CHANNEL1(Sinh, std::sinh(c))
VW_IMAGE_MATH_CHANNEL1(Cosh, std::cosh(c))
VW_IMAGE_MATH_CHANNEL1(Tanh, std::tanh(c))
VW_IMAGE_MATH_CHANNEL1(Exp, std::exp(c))
VW_IMAGE_MATH_CHANNEL1(Log, std::log(c))
VW_IMAGE_MATH_CHANNEL1(Log10, std::log10(c))
VW_IMAGE_MATH_CHANNEL1(Ceil, std::ceil(c))
VW_IMAGE_MATH_CHANNEL1(Floor, std::floor(c))
VW_IMAGE_MATH_CHANNEL1(Sqrt, std::sqrt(c))
VW_IMAGE_MATH_CHANNEL1(Asinh, std::asinh(c))
VW_IMAGE_MATH_CHANNEL1(Acosh, std::acosh(c))
VW_IMAGE_MATH_CHANNEL1(Atanh, std::atanh(c))
VW_IMAGE_MATH_CHANNEL1(Cbrt, std::cbrt(c))
VW_IMAGE_MATH_CHANNEL1(Exp2, std::exp2(c))
VW_IMAGE_MATH_CHANNEL1(Expm1, std::expm1(c))
VW_IMAGE_MATH_CHANNEL1(Log2, std::log2(c))
VW_IMAGE_MATH_CHANNEL1(Log1p, std::log1p(c))
VW_IMAGE_MATH_CHANNEL1(Tgamma, std::tgamma(c))
VW_IMAGE_MATH_CHANNEL1(Lgamma, std::lgamma(c))
VW_IMAGE_MATH_CHANNEL1(Round, std::round(c))
VW_IMAGE_MATH_CHANNEL1(Trunc, std::trunc(c))
VW_IMAGE_MATH_CHANNEL1(Real, std::real(c))
VW_IMAGE_MATH_CHANNEL1(Imag, std::imag(c))
VW_IMAGE_MATH_CHANNEL1(Square, c * c)

VW_IMAGE_MATH_CHANNEL2(Atan2, std::atan2(x, y))
VW_IMAGE_MATH_CHANNEL2(Pow, std::pow(x, y))
VW_IMAGE_MATH_CHANNEL2(Hypot, std::hypot(x, y))
VW_IMAGE_MATH_CHANNEL2(Copysign, std::copysign(x, y))
VW_IMAGE_MATH_CHANNEL2(Fdim, std::fdim(x, y))

#undef VW_IMAGE_MATH_CHANNEL1
#undef VW_IMAGE_MATH_CHANNEL2

/// |c|; unsigned channels unchanged, complex ones give their modulus. Small integer
/// channels keep their type (|int8(-128)| wraps, as a cast of std::abs would).
struct AbsChannel {
  template <class C> constexpr C operator()(C const& c) const
    requires(std::is_unsigned_v<C>)
  {
    return c;
  }
  template <class C> constexpr auto operator()(C const& c) const -> decltype(std::abs(c))
    requires(!std::is_unsigned_v<C>)
  {
    return std::abs(c);
  }
};
/// The complex conjugate; a real channel is its own conjugate (unlike std::conj, which
/// would make it complex).
struct ConjChannel {
  template <class C> constexpr C operator()(C const& c) const {
    if constexpr (IsComplex_v<C>) return std::conj(c);
    else return c;
  }
};
/// The smaller / larger channel, in the common type (written so they vectorize to min/max).
struct MinChannel {
  template <class X, class Y>
  constexpr auto operator()(X const& x, Y const& y) const -> std::common_type_t<X, Y>
    requires std::totally_ordered_with<X, Y>
  {
    using R = std::common_type_t<X, Y>;
    return R(y) < R(x) ? R(y) : R(x);
  }
};
struct MaxChannel {
  template <class X, class Y>
  constexpr auto operator()(X const& x, Y const& y) const -> std::common_type_t<X, Y>
    requires std::totally_ordered_with<X, Y>
  {
    using R = std::common_type_t<X, Y>;
    return R(x) < R(y) ? R(y) : R(x);
  }
};

} // namespace detail

// ---- The functions on images --------------------------------------------------------
// Taking ImageViewBase<V> const& makes these more specialized than the pixel overloads of
// PixelMath.h, so a call never becomes ambiguous, and keeps them off everything that is
// not an image.

#define VW_IMAGE_MATH_UNARY(func, Name)                                                      \
  template <class V> auto func(ImageViewBase<V> const& image) {                              \
    return detail::make_unary_view<detail::PerChannel<detail::Name##Channel>>(image.impl()); \
  }
#define VW_IMAGE_MATH_BINARY(func, Name)                                                     \
  template <class A, class B> auto func(ImageViewBase<A> const& a, ImageViewBase<B> const& b) { \
    return detail::make_binary_view<detail::PerChannel<detail::Name##Channel>>(a.impl(),      \
                                                                               b.impl());     \
  }                                                                                          \
  template <class A, detail::ImageMathValue B> auto func(ImageViewBase<A> const& a, B const& b) { \
    return detail::make_binary_view<detail::PerChannel<detail::Name##Channel>>(a.impl(), b);  \
  }                                                                                          \
  template <detail::ImageMathValue A, class B> auto func(A const& a, ImageViewBase<B> const& b) { \
    return detail::make_binary_view<detail::PerChannel<detail::Name##Channel>>(a, b.impl());  \
  }

VW_IMAGE_MATH_UNARY(sin, Sin)
VW_IMAGE_MATH_UNARY(cos, Cos)
VW_IMAGE_MATH_UNARY(tan, Tan)
VW_IMAGE_MATH_UNARY(asin, Asin)
VW_IMAGE_MATH_UNARY(acos, Acos)
VW_IMAGE_MATH_UNARY(atan, Atan)
VW_IMAGE_MATH_UNARY(sinh, Sinh)
VW_IMAGE_MATH_UNARY(cosh, Cosh)
VW_IMAGE_MATH_UNARY(tanh, Tanh)
VW_IMAGE_MATH_UNARY(exp, Exp)
VW_IMAGE_MATH_UNARY(log, Log)
VW_IMAGE_MATH_UNARY(log10, Log10)
VW_IMAGE_MATH_UNARY(ceil, Ceil)
VW_IMAGE_MATH_UNARY(floor, Floor)
VW_IMAGE_MATH_UNARY(sqrt, Sqrt)
VW_IMAGE_MATH_UNARY(asinh, Asinh)
VW_IMAGE_MATH_UNARY(acosh, Acosh)
VW_IMAGE_MATH_UNARY(atanh, Atanh)
VW_IMAGE_MATH_UNARY(cbrt, Cbrt)
VW_IMAGE_MATH_UNARY(exp2, Exp2)
VW_IMAGE_MATH_UNARY(expm1, Expm1)
VW_IMAGE_MATH_UNARY(log2, Log2)
VW_IMAGE_MATH_UNARY(log1p, Log1p)
VW_IMAGE_MATH_UNARY(tgamma, Tgamma)
VW_IMAGE_MATH_UNARY(lgamma, Lgamma)
VW_IMAGE_MATH_UNARY(round, Round)
VW_IMAGE_MATH_UNARY(trunc, Trunc)
VW_IMAGE_MATH_UNARY(abs, Abs)
VW_IMAGE_MATH_UNARY(real, Real)
VW_IMAGE_MATH_UNARY(imag, Imag)
VW_IMAGE_MATH_UNARY(conj, Conj)
VW_IMAGE_MATH_UNARY(square, Square)

VW_IMAGE_MATH_BINARY(atan2, Atan2)
VW_IMAGE_MATH_BINARY(pow, Pow)
VW_IMAGE_MATH_BINARY(hypot, Hypot)
VW_IMAGE_MATH_BINARY(copysign, Copysign)
VW_IMAGE_MATH_BINARY(fdim, Fdim)
VW_IMAGE_MATH_BINARY(min, Min)
VW_IMAGE_MATH_BINARY(max, Max)

#undef VW_IMAGE_MATH_UNARY
#undef VW_IMAGE_MATH_BINARY

} // namespace vw

#endif // VW_IMAGE_IMAGE_MATH_FUNCTIONS_H
