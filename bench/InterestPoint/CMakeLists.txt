# InterestPoint benchmarks: one program per Bench*.cc, timed next to OpenCV's features2d
# (SIFT, BFMatcher, FLANN) and calib3d (findHomography), the peers; none is built without it.
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs features2d flann calib3d)
if(OpenCV_FOUND AND TARGET vwInterestPoint)
  vw_add_opencv_benchmarks(bench_ip LIBRARIES vwInterestPoint)
else()
  message(STATUS "OpenCV not found: the InterestPoint benchmarks (bench/InterestPoint) are not built")
endif()
