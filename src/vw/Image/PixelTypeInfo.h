// Pixel traits (table 5.4): channel type and count, channel casts, compound/masked tests,
// real/complex variants, ChannelRange, compound_select_channel and VW_DECLARE_PIXEL_TYPE.
//
// Any type is a pixel: by default it is a single channel whose channel type is the type
// itself (int, float, std::complex<double>, ...). Compound pixel types (PixelRGB<T>,
// Vector<T,N>, PixelMask<C>, ...) specialize the traits, usually through the macro.
#ifndef VW_IMAGE_PIXEL_TYPE_INFO_H
#define VW_IMAGE_PIXEL_TYPE_INFO_H

#include <vw/FundamentalTypes.h>
#include <vw/Math/Vector.h>

#include <complex>
#include <cstddef>
#include <limits>
#include <type_traits>

namespace vw {

template <class ChildT> class PixelMask;

// ---- The traits a compound pixel type specializes --------------------------------------

/// The type of one channel of the pixel; a non-compound pixel is its own channel type.
template <class PixelT> struct PixelChannelType { using type = PixelT; };
/// How many channels the pixel has (1 for a non-compound pixel).
template <class PixelT> struct PixelNumChannels : std::integral_constant<std::size_t, 1> {};
/// The same kind of pixel with channel type NewChT (a non-compound pixel becomes NewChT).
template <class PixelT, class NewChT> struct PixelChannelCast { using type = NewChT; };
/// True for multi-channel pixel types (also for one-channel classes such as PixelGray).
template <class PixelT> struct IsCompound : std::false_type {};

template <class P> struct PixelChannelType<P const> : PixelChannelType<P> {};
template <class P> struct PixelNumChannels<P const> : PixelNumChannels<P> {};
template <class P> struct IsCompound<P const> : IsCompound<P> {};

template <class P> using PixelChannelType_t = typename PixelChannelType<P>::type;
template <class P> inline constexpr std::size_t PixelNumChannels_v = PixelNumChannels<P>::value;
template <class P, class C> using PixelChannelCast_t = typename PixelChannelCast<P, C>::type;
template <class P> inline constexpr bool IsCompound_v = IsCompound<std::remove_cvref_t<P>>::value;

/// The spec's name for IsCompound.
template <class P> using PixelIsCompound = IsCompound<P>;
template <class P> inline constexpr bool PixelIsCompound_v = IsCompound_v<P>;

/// For any compound type (pixels, vectors): the element type, or the type itself.
template <class T> using CompoundChannelType = PixelChannelType<T>;
template <class T> using CompoundChannelType_t = PixelChannelType_t<T>;
template <class T> using CompoundNumChannels = PixelNumChannels<T>;
template <class T> inline constexpr std::size_t CompoundNumChannels_v = PixelNumChannels_v<T>;

// ---- Derived traits --------------------------------------------------------------------

namespace detail {
template <class T> struct MakeRealChannel { using type = T; };
template <class T> struct MakeRealChannel<std::complex<T>> { using type = T; };
template <class T> struct MakeComplexChannel { using type = std::complex<T>; };
template <class T> struct MakeComplexChannel<std::complex<T>> { using type = std::complex<T>; };
} // namespace detail

/// The pixel with its complex channels replaced by their real type (float for complex<float>).
template <class PixelT> struct PixelMakeReal {
  using type = PixelChannelCast_t<
      PixelT, typename detail::MakeRealChannel<PixelChannelType_t<PixelT>>::type>;
};
/// The pixel with complex channels (complex<float> for float; complex stays complex).
template <class PixelT> struct PixelMakeComplex {
  using type = PixelChannelCast_t<
      PixelT, typename detail::MakeComplexChannel<PixelChannelType_t<PixelT>>::type>;
};
template <class P> using PixelMakeReal_t = typename PixelMakeReal<P>::type;
template <class P> using PixelMakeComplex_t = typename PixelMakeComplex<P>::type;

/// True for PixelMask<...>.
template <class PixelT> struct IsMasked : std::false_type {};
template <class C> struct IsMasked<PixelMask<C>> : std::true_type {};
template <class P> struct IsMasked<P const> : IsMasked<P> {};
template <class P> inline constexpr bool IsMasked_v = IsMasked<std::remove_cvref_t<P>>::value;

/// The pixel without its PixelMask wrapper (the type itself when it is not masked).
template <class PixelT> struct UnmaskedPixelType { using type = PixelT; };
template <class C> struct UnmaskedPixelType<PixelMask<C>> { using type = C; };
template <class P> using UnmaskedPixelType_t = typename UnmaskedPixelType<P>::type;

/// Two pixel types of one family: the same kind of pixel, channel types aside.
template <class A, class B>
inline constexpr bool IsSamePixelFamily_v =
    std::is_same_v<PixelChannelCast_t<A, PixelChannelType_t<B>>, B>;

/// A pixel: a scalar (table 3.1, std::complex) or a type declared compound.
template <class P>
concept PixelType = Scalar<P> || IsCompound_v<P>;

// ---- Declaring a pixel type -------------------------------------------------------------

/// Specializes the traits for a template PixelName<ChannelT> with N channels. Invoke it
/// inside namespace vw (C++ forbids a qualified partial specialization there; from the
/// global namespace write the four specializations by hand as vw::PixelChannelType<...>).
#define VW_DECLARE_PIXEL_TYPE(PixelName, N)                                                 \
  template <class ChannelT> struct PixelChannelType<PixelName<ChannelT>> {                 \
    using type = ChannelT;                                                                  \
  };                                                                                        \
  template <class ChannelT>                                                                 \
  struct PixelNumChannels<PixelName<ChannelT>> : std::integral_constant<std::size_t, (N)> {}; \
  template <class OldChT, class NewChT> struct PixelChannelCast<PixelName<OldChT>, NewChT> { \
    using type = PixelName<NewChT>;                                                         \
  };                                                                                        \
  template <class ChannelT> struct IsCompound<PixelName<ChannelT>> : std::true_type {}

// Vector<T,N> (fixed size) is a pixel with N channels.
template <class T, std::size_t N>
  requires(N > 0)
struct PixelChannelType<math::Vector<T, N>> { using type = T; };
template <class T, std::size_t N>
  requires(N > 0)
struct PixelNumChannels<math::Vector<T, N>> : std::integral_constant<std::size_t, N> {};
template <class T, std::size_t N, class NewChT>
  requires(N > 0)
struct PixelChannelCast<math::Vector<T, N>, NewChT> { using type = math::Vector<NewChT, N>; };
template <class T, std::size_t N>
  requires(N > 0)
struct IsCompound<math::Vector<T, N>> : std::true_type {};

// ---- Channel ranges ---------------------------------------------------------------------

/// The nominal range of a channel type: [0, 1] for floating point, [0, numeric max] for
/// integers (0 is black or transparent, max() is full intensity or opaque).
template <class T> struct ChannelRange {
  static constexpr T max() {
    if constexpr (std::is_floating_point_v<T>) return T(1);
    else return std::numeric_limits<T>::max();
  }
  static constexpr T min() { return T(0); }
};
template <class T> struct ChannelRange<std::complex<T>> {
  static constexpr std::complex<T> max() { return std::complex<T>(ChannelRange<T>::max()); }
  static constexpr std::complex<T> min() { return std::complex<T>(0); }
};
template <class T> struct ChannelRange<T const> : ChannelRange<T> {};

// ---- Channel access ---------------------------------------------------------------------

/// Channel i of any pixel, as ResultT (which may be a reference type for writing:
/// `compound_select_channel<float&>(p, 1) = 2`). A non-compound pixel has only channel 0,
/// itself.
template <class ResultT, class PixelT>
constexpr ResultT compound_select_channel(PixelT&& pixel, std::size_t i) {
  if constexpr (IsCompound_v<PixelT>) {
    return static_cast<ResultT>(pixel[i]);
  } else {
    (void)i;
    return static_cast<ResultT>(pixel);
  }
}

} // namespace vw

#endif // VW_IMAGE_PIXEL_TYPE_INFO_H
