// The portable scalar typedefs of table 5.1 (int8 ... float64) and the IsScalar trait.
#ifndef VW_FUNDAMENTAL_TYPES_H
#define VW_FUNDAMENTAL_TYPES_H

#include <complex>
#include <cstdint>
#include <type_traits>

namespace vw {

using int8 = std::int8_t;
using uint8 = std::uint8_t;
using int16 = std::int16_t;
using uint16 = std::uint16_t;
using int32 = std::int32_t;
using uint32 = std::uint32_t;
using int64 = std::int64_t;
using uint64 = std::uint64_t;
using float32 = float;
using float64 = double;

static_assert(sizeof(float32) == 4 && sizeof(float64) == 8, "IEEE float32/float64 expected");

/// True for the built-in arithmetic types and std::complex of them: the types a scalar
/// product or sum may take. Specialize it for your own scalar types (bigints, ...).
template <class T> struct IsScalar : std::is_arithmetic<T> {};
template <class T> struct IsScalar<std::complex<T>> : std::is_arithmetic<T> {};
template <class T> struct IsScalar<T const> : IsScalar<T> {};
template <class T> struct IsScalar<T volatile> : IsScalar<T> {};
template <class T> struct IsScalar<T const volatile> : IsScalar<T> {};

template <class T> inline constexpr bool IsScalar_v = IsScalar<T>::value;

/// The concept form of IsScalar, for constraining templates (`template <Scalar S> ...`).
template <class T> concept Scalar = IsScalar<std::remove_cvref_t<T>>::value;

/// True for std::complex<T>.
template <class T> struct IsComplex : std::false_type {};
template <class T> struct IsComplex<std::complex<T>> : std::true_type {};
template <class T> inline constexpr bool IsComplex_v = IsComplex<std::remove_cvref_t<T>>::value;

} // namespace vw

#endif // VW_FUNDAMENTAL_TYPES_H
