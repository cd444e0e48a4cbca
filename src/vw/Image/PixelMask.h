// PixelMask<ChildT> (section 4.5): a pixel plus a validity channel, and the pixel-type-safe
// validity functions of table 4.10 (is_transparent, is_valid, validate, invalidate, toggle,
// remove_mask).
//
// The validity is stored in the child's channel type: ChannelRange max is valid, 0 invalid.
// Arithmetic and the PixelMath functions apply to the child's channels; the result is valid
// iff every masked operand is (see PixelApply.h and PixelArithmetic.h).
#ifndef VW_IMAGE_PIXEL_MASK_H
#define VW_IMAGE_PIXEL_MASK_H

#include <vw/Image/PixelApply.h>
#include <vw/Image/PixelArithmetic.h>
#include <vw/Image/PixelColor.h>
#include <vw/Image/PixelTypeInfo.h>

#include <cstddef>
#include <ostream>
#include <type_traits>

namespace vw {

template <class ChildT> class PixelMask {
  static_assert(!IsMasked_v<ChildT>, "a PixelMask of a PixelMask is not supported");

public:
  using child_type = ChildT;
  using channel_type = PixelChannelType_t<ChildT>;
  /// The child's channels, then the validity.
  static constexpr std::size_t num_channels = PixelNumChannels_v<ChildT> + 1;

  /// A zero, invalid pixel.
  constexpr PixelMask() : m_child{}, m_valid{} {}

  /// A valid pixel from anything its child is constructible from (implicit when the child
  /// is implicitly convertible): `PixelMask<float> m = 2.0f;`.
  template <class C>
    requires(!IsMasked_v<C> && std::is_constructible_v<ChildT, C const&>)
  constexpr explicit(!std::is_convertible_v<C const&, ChildT>) PixelMask(C const& child)
      : m_child(child), m_valid(ChannelRange<channel_type>::max()) {}

  /// A valid pixel from the child's channel values: PixelMask<PixelRGB<uint8>>(1, 2, 3).
  template <class... A>
    requires(sizeof...(A) >= 2 && std::is_constructible_v<ChildT, A...>)
  constexpr PixelMask(A... channels)
      : m_child(channels...), m_valid(ChannelRange<channel_type>::max()) {}

  /// From another mask: the child converts, the validity carries over.
  template <class C>
    requires(!std::is_same_v<C, ChildT> && std::is_constructible_v<ChildT, C const&>)
  constexpr explicit(!std::is_convertible_v<C const&, ChildT>) PixelMask(PixelMask<C> const& other)
      : m_child(other.child()),
        m_valid(other.valid() ? ChannelRange<channel_type>::max() : channel_type(0)) {}

  /// A pixel with the given child and validity.
  static constexpr PixelMask with_validity(ChildT const& child, bool valid) {
    PixelMask p(child);
    if (!valid) p.invalidate();
    return p;
  }

  constexpr channel_type& operator[](std::size_t i) {
    return i < num_channels - 1 ? compound_select_channel<channel_type&>(m_child, i) : m_valid;
  }
  constexpr channel_type const& operator[](std::size_t i) const {
    return i < num_channels - 1 ? compound_select_channel<channel_type const&>(m_child, i)
                                : m_valid;
  }
  constexpr channel_type& operator()(std::size_t i) { return (*this)[i]; }
  constexpr channel_type const& operator()(std::size_t i) const { return (*this)[i]; }

  constexpr ChildT& child() { return m_child; }
  constexpr ChildT const& child() const { return m_child; }

  constexpr bool valid() const { return m_valid != channel_type(0); }
  constexpr void validate() { m_valid = ChannelRange<channel_type>::max(); }
  constexpr void invalidate() { m_valid = channel_type(0); }
  constexpr void toggle() {
    if (valid()) invalidate();
    else validate();
  }

private:
  ChildT m_child;
  channel_type m_valid;
};

template <class C> struct PixelChannelType<PixelMask<C>> { using type = PixelChannelType_t<C>; };
template <class C>
struct PixelNumChannels<PixelMask<C>>
    : std::integral_constant<std::size_t, PixelNumChannels_v<C> + 1> {};
template <class C, class NewChT> struct PixelChannelCast<PixelMask<C>, NewChT> {
  using type = PixelMask<PixelChannelCast_t<C, NewChT>>;
};
template <class C> struct IsCompound<PixelMask<C>> : std::true_type {};

/// PixelMask(child,valid) or PixelMask(child,invalid).
template <class C> std::ostream& operator<<(std::ostream& os, PixelMask<C> const& p) {
  os << "PixelMask(";
  if constexpr (std::is_integral_v<C> && sizeof(C) == 1) os << int(p.child());
  else os << p.child();
  return os << (p.valid() ? ",valid)" : ",invalid)");
}

// ---- Table 4.10 ---------------------------------------------------------------------------

/// Not valid (a mask), or fully transparent (an alpha pixel with alpha 0); else false.
template <class PixelT> constexpr bool is_transparent(PixelT const& p) {
  if constexpr (IsMasked_v<PixelT>) return !p.valid();
  else if constexpr (requires { p.a(); }) return p.a() == PixelChannelType_t<PixelT>(0);
  else return false;
}
/// A mask's validity; any other pixel is valid.
template <class PixelT> constexpr bool is_valid(PixelT const& p) {
  if constexpr (IsMasked_v<PixelT>) return p.valid();
  else return true;
}
/// Makes a mask valid; no-op for other pixels.
template <class PixelT> constexpr void validate(PixelT& p) {
  if constexpr (IsMasked_v<PixelT>) p.validate();
}
/// Makes a mask invalid; no-op for other pixels.
template <class PixelT> constexpr void invalidate(PixelT& p) {
  if constexpr (IsMasked_v<PixelT>) p.invalidate();
}
/// Flips a mask's validity; no-op for other pixels.
template <class PixelT> constexpr void toggle(PixelT& p) {
  if constexpr (IsMasked_v<PixelT>) p.toggle();
}
/// The child of a mask; any other pixel itself.
template <class PixelT> constexpr UnmaskedPixelType_t<PixelT> remove_mask(PixelT const& p) {
  if constexpr (IsMasked_v<PixelT>) return p.child();
  else return p;
}

} // namespace vw

#endif // VW_IMAGE_PIXEL_MASK_H
