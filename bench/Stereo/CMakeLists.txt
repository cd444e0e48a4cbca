# Stereo benchmarks: one program per Bench*.cc, timed next to OpenCV's calib3d (StereoBM,
# StereoSGBM) and video (findTransformECC, the sub-pixel peer); none is built without it.
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs calib3d video)
if(OpenCV_FOUND AND TARGET vwStereo)
  vw_add_opencv_benchmarks(bench_stereo LIBRARIES vwStereo)
else()
  message(STATUS "OpenCV not found: the Stereo benchmarks (bench/Stereo) are not built")
endif()
