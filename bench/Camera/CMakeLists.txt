# Camera benchmarks: one program per Bench*.cc, timed next to OpenCV (the peer) when it is
# installed; every program here needs it, so none is built without it.
find_package(OpenCV QUIET COMPONENTS core imgproc calib3d)
if(OpenCV_FOUND)
  vw_add_opencv_benchmarks(bench_camera LIBRARIES vwCamera)
else()
  message(STATUS "OpenCV not found: the Camera benchmarks (bench/Camera) are not built")
endif()
