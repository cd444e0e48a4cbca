if(NOT LAPACK_FOUND)
  message(FATAL_ERROR "The Math module needs LAPACK (Debian: liblapack-dev or libopenblas-dev)")
endif()
vw_add_module(Math DEPENDS Core PRIVATE_LIBRARIES LAPACK::LAPACK)

# Must-not-compile tests: what the type system must reject (tests/compile_fail/*.cc are not
# globbed into the test executable).
if(VW_BUILD_TESTS)
  vw_add_compile_fail_test(math.compile_fail.vector_z
    ${CMAKE_CURRENT_SOURCE_DIR}/tests/compile_fail/VectorZOnVector2.cc vwMath)
  vw_add_compile_fail_test(math.compile_fail.cross_prod_2d
    ${CMAKE_CURRENT_SOURCE_DIR}/tests/compile_fail/CrossProdOfVector2.cc vwMath)
  vw_add_compile_fail_test(math.compile_fail.vector_size_mismatch
    ${CMAKE_CURRENT_SOURCE_DIR}/tests/compile_fail/VectorSizeMismatch.cc vwMath)
endif()
