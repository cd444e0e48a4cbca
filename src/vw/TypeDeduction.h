// Result types of arithmetic (table 5.2): SumType, DifferenceType, ProductType, QuotientType.
//
// For built-in numbers they are exactly what C++ gives (uint8 + uint8 is int, int * float is
// float). std::complex mixes with any real type (complex<float> + double is complex<double>,
// which plain C++ refuses to compile). For other types: a type with itself gives itself, a
// built-in number with a user-defined type gives the user-defined type, and otherwise the
// type of the expression itself. Specialize the four templates for a type with unusual rules.
#ifndef VW_TYPE_DEDUCTION_H
#define VW_TYPE_DEDUCTION_H

#include <vw/FundamentalTypes.h>

#include <complex>
#include <functional>
#include <type_traits>
#include <utility>

namespace vw {
namespace detail {

template <class T> struct RealPart { using type = T; };
template <class T> struct RealPart<std::complex<T>> { using type = T; };

template <class Op, class T1, class T2, class Enable = void> struct ArithmeticResult;

// Built-in with built-in: the language's own usual arithmetic conversions.
template <class Op, class T1, class T2>
struct ArithmeticResult<Op, T1, T2,
                        std::enable_if_t<std::is_arithmetic_v<T1> && std::is_arithmetic_v<T2>>> {
  using type = decltype(Op{}(std::declval<T1>(), std::declval<T2>()));
};

// A complex operand: complex of the result of the real parts.
template <class Op, class T1, class T2>
struct ArithmeticResult<Op, T1, T2,
                        std::enable_if_t<(IsComplex_v<T1> || IsComplex_v<T2>) &&
                                         IsScalar_v<T1> && IsScalar_v<T2>>> {
  using type = std::complex<typename ArithmeticResult<Op, typename RealPart<T1>::type,
                                                      typename RealPart<T2>::type>::type>;
};

// A user-defined type: with itself, or with a built-in scalar, it is the user type.
template <class Op, class T1, class T2> constexpr auto user_type_result() {
  if constexpr (std::is_same_v<T1, T2> || IsScalar_v<T2>) return std::type_identity<T1>{};
  else if constexpr (IsScalar_v<T1>) return std::type_identity<T2>{};
  else return std::type_identity<decltype(Op{}(std::declval<T1>(), std::declval<T2>()))>{};
}

template <class Op, class T1, class T2>
struct ArithmeticResult<Op, T1, T2, std::enable_if_t<!IsScalar_v<T1> || !IsScalar_v<T2>>> {
  using type = typename decltype(user_type_result<Op, T1, T2>())::type;
};

} // namespace detail

template <class T1, class T2> struct SumType {
  using type = typename detail::ArithmeticResult<std::plus<>, T1, T2>::type;
};
template <class T1, class T2> struct DifferenceType {
  using type = typename detail::ArithmeticResult<std::minus<>, T1, T2>::type;
};
template <class T1, class T2> struct ProductType {
  using type = typename detail::ArithmeticResult<std::multiplies<>, T1, T2>::type;
};
template <class T1, class T2> struct QuotientType {
  using type = typename detail::ArithmeticResult<std::divides<>, T1, T2>::type;
};

template <class T1, class T2> using SumType_t = typename SumType<T1, T2>::type;
template <class T1, class T2> using DifferenceType_t = typename DifferenceType<T1, T2>::type;
template <class T1, class T2> using ProductType_t = typename ProductType<T1, T2>::type;
template <class T1, class T2> using QuotientType_t = typename QuotientType<T1, T2>::type;

} // namespace vw

#endif // VW_TYPE_DEDUCTION_H
