// Per-channel arithmetic on pixels (sections 4.2, 5.2): pixel op pixel of the same family,
// pixel op scalar, scalar op pixel, compound assignment, unary minus, == and !=, and the
// matching SumType/DifferenceType/ProductType/QuotientType specializations.
//
// A result channel is SumType (etc.) of the operand channels, so the rules are C++'s:
// PixelRGB<uint8> + PixelRGB<uint8> is PixelRGB<int>, PixelRGB<float> * 2.0 is
// PixelRGB<double>. Mixing families (PixelGray * PixelRGB) does not compile. Division is
// plain C++ division (an integer channel divided by zero is undefined).
//
// The operators take the color pixels and PixelMask (any compound type that is not a
// math::Vector, which has its own operators in vw::math).
#ifndef VW_IMAGE_PIXEL_ARITHMETIC_H
#define VW_IMAGE_PIXEL_ARITHMETIC_H

#include <vw/Image/PixelApply.h>
#include <vw/Image/PixelTypeInfo.h>
#include <vw/Math/VectorConcepts.h>
#include <vw/TypeDeduction.h>

#include <type_traits>
#include <utility>

namespace vw {
namespace detail {

/// Pixels that the operators of this header apply to.
template <class P>
concept ArithmeticPixel = IsCompound_v<P> && !math::VectorLike<P>;

/// A non-compound operand of the operators must be a scalar (or a masked scalar).
template <class P>
concept ScalarOperand = Scalar<UnmaskedPixelType_t<std::remove_cvref_t<P>>>;

template <class A, class B>
concept PixelOperands =
    (ArithmeticPixel<A> || ArithmeticPixel<B>) && ChannelwiseCompatible<A, B> &&
    (!IsBroadcast_v<A> || ScalarOperand<A>) && (!IsBroadcast_v<B> || ScalarOperand<B>);

// Each channel is converted to the deduced result type first, then combined.
struct ChannelSum {
  template <class X, class Y> constexpr auto operator()(X const& x, Y const& y) const {
    using R = SumType_t<X, Y>;
    return static_cast<R>(static_cast<R>(x) + static_cast<R>(y));
  }
};
struct ChannelDifference {
  template <class X, class Y> constexpr auto operator()(X const& x, Y const& y) const {
    using R = DifferenceType_t<X, Y>;
    return static_cast<R>(static_cast<R>(x) - static_cast<R>(y));
  }
};
struct ChannelProduct {
  template <class X, class Y> constexpr auto operator()(X const& x, Y const& y) const {
    using R = ProductType_t<X, Y>;
    return static_cast<R>(static_cast<R>(x) * static_cast<R>(y));
  }
};
struct ChannelQuotient {
  template <class X, class Y> constexpr auto operator()(X const& x, Y const& y) const {
    using R = QuotientType_t<X, Y>;
    return static_cast<R>(static_cast<R>(x) / static_cast<R>(y));
  }
};

/// `a op= b` keeps a's type: the result of `a op b` must be a's family (not masked unless a is).
template <class A, class R>
concept AssignableResult = std::is_same_v<PixelChannelCast_t<R, PixelChannelType_t<A>>, A>;

template <class X, class Y> constexpr bool channel_equal(X const& x, Y const& y) {
  if constexpr (std::is_integral_v<X> && std::is_integral_v<Y> && !std::is_same_v<X, bool> &&
                !std::is_same_v<Y, bool> && std::is_signed_v<X> != std::is_signed_v<Y>)
    return std::cmp_equal(x, y);
  else return x == y;
}

} // namespace detail

template <class A, class B>
  requires detail::PixelOperands<A, B>
constexpr auto operator+(A const& a, B const& b) {
  return apply_per_pixel_channel(detail::ChannelSum{}, a, b);
}
template <class A, class B>
  requires detail::PixelOperands<A, B>
constexpr auto operator-(A const& a, B const& b) {
  return apply_per_pixel_channel(detail::ChannelDifference{}, a, b);
}
template <class A, class B>
  requires detail::PixelOperands<A, B>
constexpr auto operator*(A const& a, B const& b) {
  return apply_per_pixel_channel(detail::ChannelProduct{}, a, b);
}
template <class A, class B>
  requires detail::PixelOperands<A, B>
constexpr auto operator/(A const& a, B const& b) {
  return apply_per_pixel_channel(detail::ChannelQuotient{}, a, b);
}

template <detail::ArithmeticPixel P> constexpr auto operator-(P const& p) {
  return apply_per_pixel_channel([](auto const& c) { return -c; }, p);
}

template <detail::ArithmeticPixel A, class B>
  requires detail::PixelOperands<A, B> &&
           detail::AssignableResult<A, decltype(std::declval<A>() + std::declval<B>())>
constexpr A& operator+=(A& a, B const& b) {
  return a = pixel_channel_cast<PixelChannelType_t<A>>(a + b);
}
template <detail::ArithmeticPixel A, class B>
  requires detail::PixelOperands<A, B> &&
           detail::AssignableResult<A, decltype(std::declval<A>() - std::declval<B>())>
constexpr A& operator-=(A& a, B const& b) {
  return a = pixel_channel_cast<PixelChannelType_t<A>>(a - b);
}
template <detail::ArithmeticPixel A, class B>
  requires detail::PixelOperands<A, B> &&
           detail::AssignableResult<A, decltype(std::declval<A>() * std::declval<B>())>
constexpr A& operator*=(A& a, B const& b) {
  return a = pixel_channel_cast<PixelChannelType_t<A>>(a * b);
}
template <detail::ArithmeticPixel A, class B>
  requires detail::PixelOperands<A, B> &&
           detail::AssignableResult<A, decltype(std::declval<A>() / std::declval<B>())>
constexpr A& operator/=(A& a, B const& b) {
  return a = pixel_channel_cast<PixelChannelType_t<A>>(a / b);
}

/// Pixels of one family are equal when every channel is (masks: child and validity).
template <detail::ArithmeticPixel A, detail::ArithmeticPixel B>
  requires IsSamePixelFamily_v<A, B>
constexpr bool operator==(A const& a, B const& b) {
  if constexpr (IsMasked_v<A>)
    return a.valid() == b.valid() && detail::unmask(a) == detail::unmask(b);
  else if constexpr (!IsCompound_v<UnmaskedPixelType_t<A>>)  // masks of scalars
    return detail::channel_equal(a, b);
  else return [&]<std::size_t... I>(std::index_sequence<I...>) {
    return (detail::channel_equal(compound_select_channel<PixelChannelType_t<A> const&>(a, I),
                                  compound_select_channel<PixelChannelType_t<B> const&>(b, I)) &&
            ...);
  }(std::make_index_sequence<PixelNumChannels_v<A>>{});
}

// Result types of pixel arithmetic, for image math to deduce its pixel types.
template <class A, class B>
  requires detail::PixelOperands<A, B>
struct SumType<A, B> {
  using type = decltype(std::declval<A const&>() + std::declval<B const&>());
};
template <class A, class B>
  requires detail::PixelOperands<A, B>
struct DifferenceType<A, B> {
  using type = decltype(std::declval<A const&>() - std::declval<B const&>());
};
template <class A, class B>
  requires detail::PixelOperands<A, B>
struct ProductType<A, B> {
  using type = decltype(std::declval<A const&>() * std::declval<B const&>());
};
template <class A, class B>
  requires detail::PixelOperands<A, B>
struct QuotientType<A, B> {
  using type = decltype(std::declval<A const&>() / std::declval<B const&>());
};

} // namespace vw

#endif // VW_IMAGE_PIXEL_ARITHMETIC_H
