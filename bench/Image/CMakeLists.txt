# Image benchmarks, each timed next to OpenCV (a benchmark peer only: never linked into the
# library) when it is installed, and some next to a hand-fused loop over raw arrays.
find_package(OpenCV QUIET COMPONENTS core imgproc)
if(NOT OpenCV_FOUND)
  message(STATUS "OpenCV not found: the Image benchmarks run without their peer (bench_fft is not built)")
endif()

# One program from one source; with OpenCV it is linked and VW_BENCH_HAVE_OPENCV is 1.
function(vw_add_image_benchmark name source)
  if(OpenCV_FOUND)
    vw_add_benchmark(${name} ${source} LIBRARIES vwImage ${OpenCV_LIBS})
    target_include_directories(${name} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_compile_definitions(${name} PRIVATE VW_BENCH_HAVE_OPENCV=1)
  else()
    vw_add_benchmark(${name} ${source} LIBRARIES vwImage)
  endif()
endfunction()

# Image math against the hand-fused loop and OpenCV's composed calls.
vw_add_image_benchmark(bench_image_math BenchImageMath.cc)
# Filters (Filter.h) against cv::GaussianBlur, filter2D and sepFilter2D.
vw_add_image_benchmark(bench_filter BenchFilter.cc)
# Warps (homography, bilinear and bicubic) and the fused transform + filter chain, vs OpenCV.
vw_add_image_benchmark(bench_transform BenchTransform.cc)
# FFT and FFT convolution (<vw/Image/FFT.h>) against cv::dft and cv::filter2D: OpenCV only.
if(OpenCV_FOUND)
  vw_add_image_benchmark(bench_fft BenchFFT.cc)
endif()
