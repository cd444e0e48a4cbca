# Image math timed next to a hand-fused loop over raw arrays (the ceiling) and, when it is
# installed, OpenCV (a benchmark peer only: never linked into the library).
find_package(OpenCV QUIET COMPONENTS core imgproc)
if(OpenCV_FOUND)
  vw_add_benchmark(bench_image_math BenchImageMath.cc LIBRARIES vwImage ${OpenCV_LIBS})
  target_include_directories(bench_image_math SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(bench_image_math PRIVATE VW_BENCH_HAVE_OPENCV=1)
else()
  message(STATUS "OpenCV not found: bench_image_math runs without the OpenCV peer")
  vw_add_benchmark(bench_image_math BenchImageMath.cc LIBRARIES vwImage)
endif()

# Filters (Filter.h) against cv::GaussianBlur, filter2D and sepFilter2D.
if(OpenCV_FOUND)
  vw_add_benchmark(bench_filter BenchFilter.cc LIBRARIES vwImage ${OpenCV_LIBS})
  target_include_directories(bench_filter SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(bench_filter PRIVATE VW_BENCH_HAVE_OPENCV=1)
else()
  vw_add_benchmark(bench_filter BenchFilter.cc LIBRARIES vwImage)
endif()

# FFT and FFT convolution (<vw/Image/FFT.h>) against cv::dft and cv::filter2D.
if(OpenCV_FOUND)
  vw_add_benchmark(bench_fft BenchFFT.cc LIBRARIES vwImage ${OpenCV_LIBS})
  target_include_directories(bench_fft SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()

# Warps (homography, bilinear and bicubic) and the fused transform + filter chain, vs OpenCV.
if(OpenCV_FOUND)
  vw_add_benchmark(bench_transform BenchTransform.cc LIBRARIES vwImage ${OpenCV_LIBS})
  target_include_directories(bench_transform SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(bench_transform PRIVATE VW_BENCH_HAVE_OPENCV=1)
else()
  vw_add_benchmark(bench_transform BenchTransform.cc LIBRARIES vwImage)
endif()
