# Fixed-size Math kernels timed next to the same kernels in Eigen (the peer library).
if(TARGET Eigen3::Eigen)
  vw_add_benchmark(bench_math_fixed BenchFixedSize.cc LIBRARIES vwMath Eigen3::Eigen)
else()
  message(STATUS "Eigen3 not found: bench_math_fixed is not built")
endif()
