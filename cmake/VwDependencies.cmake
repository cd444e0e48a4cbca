# Finds the Debian-packaged libraries the modules use; results feed the configure summary.
find_package(Threads REQUIRED)
find_package(PkgConfig)

# LAPACK (with OpenBLAS or reference BLAS) backs <vw/Math/LinearAlgebra.h>.
find_package(LAPACK)
set(VW_HAVE_PKG_LAPACK ${LAPACK_FOUND})

if(VW_BUILD_TESTS)
  find_package(GTest REQUIRED)
  # Peer the Test*OpenCV.cc comparisons run against (never linked into the library).
  find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs calib3d features2d flann)
endif()
if(VW_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  find_package(Eigen3 3.3 NO_MODULE)   # peer for the Math benchmarks only
endif()
if(VW_BUILD_TOOLS)
  find_package(Boost 1.74 COMPONENTS program_options)
endif()
