// Tests of <vw/FundamentalTypes.h> and <vw/TypeDeduction.h> (tables 5.1 and 5.2).
#include <vw/FundamentalTypes.h>
#include <vw/TypeDeduction.h>

#include <gtest/gtest.h>

#include <type_traits>

namespace {
using namespace vw;

TEST(FundamentalTypes, SizesAndSignedness) {
  static_assert(sizeof(int8) == 1 && std::is_signed_v<int8>);
  static_assert(sizeof(uint8) == 1 && std::is_unsigned_v<uint8>);
  static_assert(sizeof(int16) == 2 && std::is_signed_v<int16>);
  static_assert(sizeof(uint16) == 2 && std::is_unsigned_v<uint16>);
  static_assert(sizeof(int32) == 4 && std::is_signed_v<int32>);
  static_assert(sizeof(uint32) == 4 && std::is_unsigned_v<uint32>);
  static_assert(sizeof(int64) == 8 && std::is_signed_v<int64>);
  static_assert(sizeof(uint64) == 8 && std::is_unsigned_v<uint64>);
  static_assert(sizeof(float32) == 4 && std::is_floating_point_v<float32>);
  static_assert(sizeof(float64) == 8 && std::is_floating_point_v<float64>);
  SUCCEED();
}

struct UserType {
  friend UserType operator+(UserType, UserType) { return {}; }
};
struct Other {};
struct Mixed {};
Mixed operator*(UserType, Other) { return {}; }

TEST(FundamentalTypes, IsScalar) {
  EXPECT_TRUE(IsScalar<int8>::value);
  EXPECT_TRUE(IsScalar<float64>::value);
  EXPECT_TRUE(IsScalar<const float>::value);
  EXPECT_TRUE(IsScalar<std::complex<float>>::value);
  EXPECT_FALSE(IsScalar<UserType>::value);
  EXPECT_FALSE(IsScalar<int*>::value);
  static_assert(std::is_base_of_v<std::true_type, IsScalar<double>>);
  static_assert(std::is_base_of_v<std::false_type, IsScalar<UserType>>);
  static_assert(Scalar<int const&>);
}

TEST(TypeDeduction, BuiltinsFollowCxxPromotion) {
  static_assert(std::is_same_v<SumType_t<uint8, uint8>, int>);
  static_assert(std::is_same_v<SumType_t<int16, float32>, float>);
  static_assert(std::is_same_v<DifferenceType_t<uint32, int32>, unsigned>);
  static_assert(std::is_same_v<ProductType_t<float32, float64>, double>);
  static_assert(std::is_same_v<QuotientType_t<int64, int32>, long>);
  static_assert(std::is_same_v<SumType<int, double>::type, double>);
  SUCCEED();
}

TEST(TypeDeduction, ComplexMixesWithReals) {
  static_assert(std::is_same_v<SumType_t<std::complex<float>, double>, std::complex<double>>);
  static_assert(std::is_same_v<ProductType_t<int, std::complex<float>>, std::complex<float>>);
  static_assert(std::is_same_v<QuotientType_t<std::complex<double>, std::complex<float>>,
                               std::complex<double>>);
  SUCCEED();
}

TEST(TypeDeduction, UserTypes) {
  static_assert(std::is_same_v<SumType_t<UserType, UserType>, UserType>);
  static_assert(std::is_same_v<ProductType_t<UserType, double>, UserType>);
  static_assert(std::is_same_v<ProductType_t<float, UserType>, UserType>);
  static_assert(std::is_same_v<ProductType_t<UserType, Other>, Mixed>);
  SUCCEED();
}

} // namespace
