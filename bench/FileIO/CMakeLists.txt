# FileIO benchmarks. bench_fileio: reading and writing 4096x4096 RGB files (PNG, JPEG, TIFF)
# next to cv::imread / cv::imwrite. bench_fileio_out_of_core: streaming a 30000x30000 TIFF
# through DiskImageView and write_image next to libvips, with the peak memory of each run.
# OpenCV and libvips are benchmark peers only, never linked into the library.
find_package(TIFF REQUIRED)  # the out-of-core benchmark writes its input with libtiff
find_package(OpenCV QUIET COMPONENTS core imgcodecs)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(VIPS QUIET IMPORTED_TARGET vips-cpp)
endif()

vw_add_benchmark(bench_fileio BenchFileIO.cc LIBRARIES vwFileIO)
target_compile_definitions(bench_fileio PRIVATE VW_TEST_DATA_DIR="${VW_TEST_DATA_DIR}")
if(OpenCV_FOUND)
  target_link_libraries(bench_fileio PRIVATE ${OpenCV_LIBS})
  target_include_directories(bench_fileio SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(bench_fileio PRIVATE VW_BENCH_HAVE_OPENCV=1)
else()
  message(STATUS "OpenCV imgcodecs not found: bench_fileio runs without its peer")
endif()

vw_add_benchmark(bench_fileio_out_of_core BenchOutOfCore.cc LIBRARIES vwFileIO TIFF::TIFF)
target_compile_definitions(bench_fileio_out_of_core PRIVATE VW_TEST_DATA_DIR="${VW_TEST_DATA_DIR}")
if(VIPS_FOUND)
  target_link_libraries(bench_fileio_out_of_core PRIVATE PkgConfig::VIPS)
  target_compile_definitions(bench_fileio_out_of_core PRIVATE VW_BENCH_HAVE_VIPS=1)
else()
  message(STATUS "libvips (vips-cpp) not found: bench_fileio_out_of_core runs without its peer")
endif()

# bench_fileio_streaming: a lazy 30000x30000 RGB expression written to PNG and JPEG through
# the ordered row-band sink, with the time and the peak resident memory.
vw_add_benchmark(bench_fileio_streaming BenchStreamingWrite.cc LIBRARIES vwFileIO)
