// The Math tests' element-by-element comparison of two matrices (any MatrixLike pair).
#ifndef VW_MATH_TESTS_MATRIXEXPECT_H
#define VW_MATH_TESTS_MATRIXEXPECT_H

#include <gtest/gtest.h>

#include <cstddef>

namespace vw::test {

/// Same size, and every element within tol.
template <class A, class B> void expect_near(A const& a, B const& b, double tol) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  for (std::size_t i = 0; i < a.rows(); ++i)
    for (std::size_t j = 0; j < a.cols(); ++j)
      EXPECT_NEAR(double(a(i, j)), double(b(i, j)), tol) << "at (" << i << "," << j << ")";
}

} // namespace vw::test

#endif // VW_MATH_TESTS_MATRIXEXPECT_H
