# Fixed-size Math kernels timed next to the same kernels in Eigen (the peer library).
if(TARGET Eigen3::Eigen)
  vw_add_benchmark(bench_math_fixed BenchFixedSize.cc LIBRARIES vwMath Eigen3::Eigen)
else()
  message(STATUS "Eigen3 not found: bench_math_fixed is not built")
endif()
# RANSAC timed next to OpenCV's findHomography (the peer).
find_package(OpenCV QUIET COMPONENTS core calib3d)
if(OpenCV_FOUND)
  vw_add_benchmark(bench_math_ransac BenchRANSAC.cc LIBRARIES vwMath ${OpenCV_LIBS})
  target_include_directories(bench_math_ransac SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
else()
  message(STATUS "OpenCV not found: bench_math_ransac is not built")
endif()
