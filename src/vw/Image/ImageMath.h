// Image math (section 4.2): the operators of table 4.3 and the functions of table 4.4 on
// whole images.
//
//   result = input - background;                      // a lazy view, rasterized here
//   background = alpha * input + (1 - alpha) * background;
//   background += 0.1f * (input - background);        // in place, one pass
//   out = pow(input, 1.8f);  out = pow(input, gamma_image);
//
// Operators: image op image, image op value and value op image for + - * /, where a value is
// a scalar or a pixel (treated as a constant image); unary -; and image op= image/value,
// which rasterizes the right-hand side into a writable view (ImageView, StridedView) in
// place. That is safe when every pixel of the right side reads only the same pixel of the
// target (as in the IIR update above), not when it reads others (img += transpose(img)).
//
// Division by zero gives zero, per channel, for every form (image / image, image / value,
// value / image), for integer and floating-point channels alike.
//
// Result pixels are those of the pixel arithmetic (PixelArithmetic.h): per channel; two
// compound pixels of one channel type keep it, integers saturating (PixelRGB<uint8> images
// sum to PixelRGB<uint8>, 200 + 100 giving 255); otherwise C++'s promotions (float image *
// float is float, float image * double is double, uint8 + uint8 is int, PixelRGB<uint8> *
// 2 is PixelRGB<int>). Pixel families do not mix: PixelGray image * PixelRGB image does not
// compile. Masked pixels propagate: a result pixel is valid iff its masked operands are.
#ifndef VW_IMAGE_IMAGE_MATH_H
#define VW_IMAGE_IMAGE_MATH_H

#include <vw/Image/ImageMathFunctions.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Image/Rasterize.h>

#include <type_traits>
#include <utility>

namespace vw {
namespace detail {

/// x / y, or zero when y is zero. The division always runs (on 1 instead of 0), so the
/// select compiles to a blend and the loop vectorizes. Keep: as ChannelArith's.
template <bool Keep> struct SafeQuotientChannel {
  template <class X, class Y> constexpr auto operator()(X const& x, Y const& y) const {
    using R = std::conditional_t<Keep && std::is_same_v<X, Y>, X, QuotientType_t<X, Y>>;
    bool const zero = (y == Y(0));
    R const q = ChannelArith<ChannelOp::quotient, Keep>{}(x, zero ? Y(1) : y);
    return zero ? R(0) : q;
  }
};
/// Safe quotient of two pixels, keeping the channel type as the pixel operators do.
struct SafeQuotientPixels {
  template <class A, class B>
  constexpr auto operator()(A const& a, B const& b) const
      -> decltype(apply_per_pixel_channel(SafeQuotientChannel<KeepsChannelType_v<A, B>>{}, a, b)) {
    return apply_per_pixel_channel(SafeQuotientChannel<KeepsChannelType_v<A, B>>{}, a, b);
  }
};
struct NegateChannel {
  template <class C> constexpr auto operator()(C const& c) const -> decltype(-c) { return -c; }
};

using SumFunc = PixelArith<ChannelOp::sum>;
using DifferenceFunc = PixelArith<ChannelOp::difference>;
using ProductFunc = PixelArith<ChannelOp::product>;
using SafeQuotientFunc = SafeQuotientPixels;
using NegateFunc = PerChannel<NegateChannel>;

/// The right-hand side of a compound assignment to a writable view.
template <class B>
concept CompoundOperand = ImageViewConcept<B> || ImageMathValue<B>;

/// dest = f(dest, b), in place, in parallel tiles.
template <class F, class DestT, class B> void assign_in_place(DestT const& dest, B const& b) {
  rasterize(make_binary_view<F>(dest, b), dest);
}

} // namespace detail

#define VW_IMAGE_MATH_OPERATOR(op, Func)                                                      \
  template <class A, class B>                                                                 \
  auto operator op(ImageViewBase<A> const& a, ImageViewBase<B> const& b) {                    \
    return detail::make_binary_view<detail::Func>(a.impl(), b.impl());                        \
  }                                                                                           \
  template <class A, detail::ImageMathValue B>                                                \
  auto operator op(ImageViewBase<A> const& a, B const& b) {                                   \
    return detail::make_binary_view<detail::Func>(a.impl(), b);                               \
  }                                                                                           \
  template <detail::ImageMathValue A, class B>                                                \
  auto operator op(A const& a, ImageViewBase<B> const& b) {                                   \
    return detail::make_binary_view<detail::Func>(a, b.impl());                               \
  }                                                                                           \
  template <class V, detail::CompoundOperand B>                                               \
    requires WritableView<V>                                                                  \
  V&& operator op##=(V&& view, B const& b) {                                                  \
    detail::assign_in_place<detail::Func>(std::as_const(view), b);                            \
    return std::forward<V>(view);                                                             \
  }

VW_IMAGE_MATH_OPERATOR(+, SumFunc)
VW_IMAGE_MATH_OPERATOR(-, DifferenceFunc)
VW_IMAGE_MATH_OPERATOR(*, ProductFunc)
VW_IMAGE_MATH_OPERATOR(/, SafeQuotientFunc)

#undef VW_IMAGE_MATH_OPERATOR

/// -image, per channel.
template <class V> auto operator-(ImageViewBase<V> const& image) {
  return detail::make_unary_view<detail::NegateFunc>(image.impl());
}

} // namespace vw

#endif // VW_IMAGE_IMAGE_MATH_H
