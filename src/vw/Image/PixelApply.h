// apply_per_pixel_channel (unary and binary) and pixel_channel_cast: the per-channel
// engine that pixel arithmetic, PixelMath and the channel casts are built on. Everything
// unrolls over the compile-time channel count: no loops with run-time bounds, no heap.
//
// Masked pixels: f applies to the child's channels only; the result is masked and valid iff
// every masked operand is valid. A non-compound operand (a scalar) of a binary call is used
// for every channel of the other operand.
#ifndef VW_IMAGE_PIXEL_APPLY_H
#define VW_IMAGE_PIXEL_APPLY_H

#include <vw/Image/PixelTypeInfo.h>

#include <cstddef>
#include <functional>
#include <type_traits>
#include <utility>

namespace vw {
namespace detail {

/// The pixel without its mask (a reference to the child), or the pixel itself.
template <class P> constexpr auto const& unmask(P const& p) {
  if constexpr (IsMasked_v<P>) return p.child();
  else return p;
}
/// false only for an invalid masked pixel.
template <class P> constexpr bool mask_valid(P const& p) {
  if constexpr (IsMasked_v<P>) return p.valid();
  else return true;
}

template <class P>
inline constexpr bool IsBroadcast_v = !IsCompound_v<UnmaskedPixelType_t<std::remove_cvref_t<P>>>;

/// Two pixels a binary per-channel function accepts: the same family once unmasked, or one
/// of them non-compound (it is broadcast to every channel).
template <class A, class B>
concept ChannelwiseCompatible =
    IsBroadcast_v<A> || IsBroadcast_v<B> ||
    IsSamePixelFamily_v<UnmaskedPixelType_t<std::remove_cvref_t<A>>,
                        UnmaskedPixelType_t<std::remove_cvref_t<B>>>;

template <class F, class P, std::size_t... I>
constexpr auto apply_unary(F& f, P const& p, std::index_sequence<I...>) {
  using R = std::remove_cvref_t<std::invoke_result_t<F&, PixelChannelType_t<P> const&>>;
  PixelChannelCast_t<P, R> result;
  ((result[I] = static_cast<R>(std::invoke(f, p[I]))), ...);
  return result;
}

// Mode: 0 both compound, 1 b broadcast, 2 a broadcast.
template <int Mode, class A, class B> struct BinaryChannels {
  using Ch = std::conditional_t<Mode == 2, B, A>;
  static constexpr decltype(auto) first(A const& a, std::size_t i) {
    if constexpr (Mode == 2) return (a);
    else return (a[i]);
  }
  static constexpr decltype(auto) second(B const& b, std::size_t i) {
    if constexpr (Mode == 1) return (b);
    else return (b[i]);
  }
};

template <int Mode, class F, class A, class B, std::size_t... I>
constexpr auto apply_binary(F& f, A const& a, B const& b, std::index_sequence<I...>) {
  using Sel = BinaryChannels<Mode, A, B>;
  using Shape = std::conditional_t<Mode == 2, B, A>;
  using R = std::remove_cvref_t<std::invoke_result_t<
      F&, decltype(Sel::first(a, 0)), decltype(Sel::second(b, 0))>>;
  PixelChannelCast_t<Shape, R> result;
  ((result[I] = static_cast<R>(std::invoke(f, Sel::first(a, I), Sel::second(b, I)))), ...);
  return result;
}

} // namespace detail

/// f applied to each channel of p: a pixel of the same family whose channel type is f's
/// result type. Works with function pointers, lambdas and functors.
template <class F, class PixelT>
constexpr auto apply_per_pixel_channel(F&& f, PixelT const& p) {
  if constexpr (IsMasked_v<PixelT>) {
    auto child = apply_per_pixel_channel(f, p.child());
    return PixelMask<decltype(child)>::with_validity(child, p.valid());
  } else if constexpr (IsCompound_v<PixelT>) {
    return detail::apply_unary(f, p, std::make_index_sequence<PixelNumChannels_v<PixelT>>{});
  } else {
    return std::invoke(f, p);
  }
}

/// f applied to corresponding channels of p1 and p2 (pixels of one family, or one of them
/// a scalar used for every channel).
template <class F, class Pixel1T, class Pixel2T>
  requires detail::ChannelwiseCompatible<Pixel1T, Pixel2T>
constexpr auto apply_per_pixel_channel(F&& f, Pixel1T const& p1, Pixel2T const& p2) {
  if constexpr (IsMasked_v<Pixel1T> || IsMasked_v<Pixel2T>) {
    auto child = apply_per_pixel_channel(f, detail::unmask(p1), detail::unmask(p2));
    return PixelMask<decltype(child)>::with_validity(
        child, detail::mask_valid(p1) && detail::mask_valid(p2));
  } else if constexpr (IsCompound_v<Pixel1T> && IsCompound_v<Pixel2T>) {
    return detail::apply_binary<0>(f, p1, p2,
                                   std::make_index_sequence<PixelNumChannels_v<Pixel1T>>{});
  } else if constexpr (IsCompound_v<Pixel1T>) {
    return detail::apply_binary<1>(f, p1, p2,
                                   std::make_index_sequence<PixelNumChannels_v<Pixel1T>>{});
  } else if constexpr (IsCompound_v<Pixel2T>) {
    return detail::apply_binary<2>(f, p1, p2,
                                   std::make_index_sequence<PixelNumChannels_v<Pixel2T>>{});
  } else {
    return std::invoke(f, p1, p2);
  }
}

/// The pixel with each channel static_cast to NewChT (no rescaling; masks keep validity).
template <class NewChT, class PixelT> constexpr auto pixel_channel_cast(PixelT const& p) {
  return apply_per_pixel_channel([](auto const& c) { return static_cast<NewChT>(c); }, p);
}

} // namespace vw

#endif // VW_IMAGE_PIXEL_APPLY_H
