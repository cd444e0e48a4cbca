// The color pixel classes of table 3.2: PixelGray, PixelGrayA, PixelRGB, PixelRGBA,
// PixelHSV, PixelXYZ. Each is N channels of T laid out like T[N] (no padding, trivially
// copyable, standard layout), zero by default, indexable and with named accessors.
//
// Conversions: to another channel type of the same family is explicit
// (PixelRGB<float>(rgb8)); to another family with the same channel type is implicit
// (PixelRGB<float> p = PixelGray<float>(0.5f)); to another family and channel type at once
// is explicit. Cross-family conversions are convert_pixel() of PixelConvert.h.
#ifndef VW_IMAGE_PIXEL_COLOR_H
#define VW_IMAGE_PIXEL_COLOR_H

#include <vw/Image/PixelTypeInfo.h>

#include <cstddef>
#include <ostream>
#include <type_traits>
#include <utility>

namespace vw {

/// Converts a pixel to another pixel type (color space and channel type); see PixelConvert.h.
template <class DstPixelT, class SrcPixelT> constexpr DstPixelT convert_pixel(SrcPixelT const& src);

namespace detail {

/// Which of the color families a type is, with the name it prints as.
template <class P> struct ColorFamily { static constexpr bool value = false; };

template <class P>
inline constexpr bool IsColorPixel_v = ColorFamily<std::remove_cvref_t<P>>::value;

/// Src converts to Dst by a color conversion: two color pixels of different families.
template <class Src, class Dst>
concept ColorConvertible = IsColorPixel_v<Src> && IsColorPixel_v<Dst> &&
                           !IsSamePixelFamily_v<Src, Dst>;

/// The storage and the conversions shared by the color pixel classes. PixelT<T> is the
/// derived class; all data lives here so the derived classes stay standard layout.
template <template <class> class PixelT, class T, std::size_t N> class ColorPixelBase {
public:
  using channel_type = T;
  static constexpr std::size_t num_channels = N;

  constexpr T& operator[](std::size_t i) { return m_ch[i]; }
  constexpr T const& operator[](std::size_t i) const { return m_ch[i]; }
  constexpr T& operator()(std::size_t i) { return m_ch[i]; }
  constexpr T const& operator()(std::size_t i) const { return m_ch[i]; }

  constexpr T* data() { return m_ch; }
  constexpr T const* data() const { return m_ch; }

  constexpr ColorPixelBase() : m_ch{} {}

  /// Same family, another channel type: each channel is static_cast (no rescaling; see
  /// pixel_channel_cast_rescale for that).
  template <class U>
    requires(!std::is_same_v<U, T>)
  constexpr explicit ColorPixelBase(PixelT<U> const& other) {
    for (std::size_t i = 0; i < N; ++i) m_ch[i] = static_cast<T>(other[i]);
  }

  /// Another color family: implicit when the channel type is the same, else explicit.
  /// (Two constructors rather than explicit(bool): GCC 12 loses explicit(bool) on
  /// inherited constructors.)
  template <class Src>
    requires ColorConvertible<Src, PixelT<T>> && std::is_same_v<PixelChannelType_t<Src>, T>
  constexpr ColorPixelBase(Src const& src) : ColorPixelBase(convert_pixel<PixelT<T>>(src)) {}
  template <class Src>
    requires ColorConvertible<Src, PixelT<T>> && (!std::is_same_v<PixelChannelType_t<Src>, T>)
  constexpr explicit ColorPixelBase(Src const& src)
      : ColorPixelBase(convert_pixel<PixelT<T>>(src)) {}

protected:
  template <class... A>
  constexpr explicit ColorPixelBase(std::in_place_t, A... values) : m_ch{values...} {}

private:
  T m_ch[N];
};

} // namespace detail

/// Grayscale: value v.
template <class T> class PixelGray : public detail::ColorPixelBase<PixelGray, T, 1> {
  using Base = detail::ColorPixelBase<PixelGray, T, 1>;

public:
  using Base::Base;
  constexpr PixelGray() = default;
  constexpr PixelGray(T v) : Base(std::in_place, v) {}
  constexpr T& v() { return (*this)[0]; }
  constexpr T const& v() const { return (*this)[0]; }
};

/// Grayscale with (premultiplied) alpha: v, a.
template <class T> class PixelGrayA : public detail::ColorPixelBase<PixelGrayA, T, 2> {
  using Base = detail::ColorPixelBase<PixelGrayA, T, 2>;

public:
  using Base::Base;
  constexpr PixelGrayA() = default;
  constexpr PixelGrayA(T v, T a) : Base(std::in_place, v, a) {}
  /// An opaque gray: alpha is ChannelRange<T>::max().
  constexpr explicit PixelGrayA(T v) : Base(std::in_place, v, ChannelRange<T>::max()) {}
  constexpr T& v() { return (*this)[0]; }
  constexpr T const& v() const { return (*this)[0]; }
  constexpr T& a() { return (*this)[1]; }
  constexpr T const& a() const { return (*this)[1]; }
};

/// RGB: r, g, b.
template <class T> class PixelRGB : public detail::ColorPixelBase<PixelRGB, T, 3> {
  using Base = detail::ColorPixelBase<PixelRGB, T, 3>;

public:
  using Base::Base;
  constexpr PixelRGB() = default;
  constexpr PixelRGB(T r, T g, T b) : Base(std::in_place, r, g, b) {}
  /// A gray: all three channels v.
  constexpr explicit PixelRGB(T v) : Base(std::in_place, v, v, v) {}
  constexpr T& r() { return (*this)[0]; }
  constexpr T const& r() const { return (*this)[0]; }
  constexpr T& g() { return (*this)[1]; }
  constexpr T const& g() const { return (*this)[1]; }
  constexpr T& b() { return (*this)[2]; }
  constexpr T const& b() const { return (*this)[2]; }
};

/// RGB with (premultiplied) alpha: r, g, b, a.
template <class T> class PixelRGBA : public detail::ColorPixelBase<PixelRGBA, T, 4> {
  using Base = detail::ColorPixelBase<PixelRGBA, T, 4>;

public:
  using Base::Base;
  constexpr PixelRGBA() = default;
  constexpr PixelRGBA(T r, T g, T b, T a) : Base(std::in_place, r, g, b, a) {}
  /// An opaque color: alpha is ChannelRange<T>::max().
  constexpr PixelRGBA(T r, T g, T b) : Base(std::in_place, r, g, b, ChannelRange<T>::max()) {}
  /// An opaque gray.
  constexpr explicit PixelRGBA(T v) : Base(std::in_place, v, v, v, ChannelRange<T>::max()) {}
  constexpr T& r() { return (*this)[0]; }
  constexpr T const& r() const { return (*this)[0]; }
  constexpr T& g() { return (*this)[1]; }
  constexpr T const& g() const { return (*this)[1]; }
  constexpr T& b() { return (*this)[2]; }
  constexpr T const& b() const { return (*this)[2]; }
  constexpr T& a() { return (*this)[3]; }
  constexpr T const& a() const { return (*this)[3]; }
};

/// HSV: hue h (a fraction of a full turn, times ChannelRange<T>::max()), saturation s and
/// value v, all in the channel range.
template <class T> class PixelHSV : public detail::ColorPixelBase<PixelHSV, T, 3> {
  using Base = detail::ColorPixelBase<PixelHSV, T, 3>;

public:
  using Base::Base;
  constexpr PixelHSV() = default;
  constexpr PixelHSV(T h, T s, T v) : Base(std::in_place, h, s, v) {}
  constexpr T& h() { return (*this)[0]; }
  constexpr T const& h() const { return (*this)[0]; }
  constexpr T& s() { return (*this)[1]; }
  constexpr T const& s() const { return (*this)[1]; }
  constexpr T& v() { return (*this)[2]; }
  constexpr T const& v() const { return (*this)[2]; }
};

/// CIE 1931 XYZ: x, y, z (Y of the white point is ChannelRange<T>::max()).
template <class T> class PixelXYZ : public detail::ColorPixelBase<PixelXYZ, T, 3> {
  using Base = detail::ColorPixelBase<PixelXYZ, T, 3>;

public:
  using Base::Base;
  constexpr PixelXYZ() = default;
  constexpr PixelXYZ(T x, T y, T z) : Base(std::in_place, x, y, z) {}
  constexpr T& x() { return (*this)[0]; }
  constexpr T const& x() const { return (*this)[0]; }
  constexpr T& y() { return (*this)[1]; }
  constexpr T const& y() const { return (*this)[1]; }
  constexpr T& z() { return (*this)[2]; }
  constexpr T const& z() const { return (*this)[2]; }
};

VW_DECLARE_PIXEL_TYPE(PixelGray, 1);
VW_DECLARE_PIXEL_TYPE(PixelGrayA, 2);
VW_DECLARE_PIXEL_TYPE(PixelRGB, 3);
VW_DECLARE_PIXEL_TYPE(PixelRGBA, 4);
VW_DECLARE_PIXEL_TYPE(PixelHSV, 3);
VW_DECLARE_PIXEL_TYPE(PixelXYZ, 3);

namespace detail {
template <class T> struct ColorFamily<PixelGray<T>> {
  static constexpr bool value = true;
  static constexpr char const* name = "PixelGray";
};
template <class T> struct ColorFamily<PixelGrayA<T>> {
  static constexpr bool value = true;
  static constexpr char const* name = "PixelGrayA";
};
template <class T> struct ColorFamily<PixelRGB<T>> {
  static constexpr bool value = true;
  static constexpr char const* name = "PixelRGB";
};
template <class T> struct ColorFamily<PixelRGBA<T>> {
  static constexpr bool value = true;
  static constexpr char const* name = "PixelRGBA";
};
template <class T> struct ColorFamily<PixelHSV<T>> {
  static constexpr bool value = true;
  static constexpr char const* name = "PixelHSV";
};
template <class T> struct ColorFamily<PixelXYZ<T>> {
  static constexpr bool value = true;
  static constexpr char const* name = "PixelXYZ";
};

/// Streams one channel; 8-bit integers print as numbers, not characters.
template <class T> void print_channel(std::ostream& os, T const& c) {
  if constexpr (std::is_integral_v<T> && sizeof(T) == 1) os << int(c);
  else os << c;
}
} // namespace detail

/// Prints the family and the channels: PixelRGB(1,2,3).
template <class P>
  requires detail::IsColorPixel_v<P>
std::ostream& operator<<(std::ostream& os, P const& p) {
  os << detail::ColorFamily<P>::name << '(';
  for (std::size_t i = 0; i < PixelNumChannels_v<P>; ++i) {
    if (i) os << ',';
    detail::print_channel(os, p[i]);
  }
  return os << ')';
}

} // namespace vw

// The conversions the constructors above call; included last so either header may come first.
#include <vw/Image/PixelConvert.h>

#endif // VW_IMAGE_PIXEL_COLOR_H
