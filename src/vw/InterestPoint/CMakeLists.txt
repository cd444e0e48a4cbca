# InterestPoint: interest point detection (scale spaces, Harris and LoG measures, the
# detectors), descriptors, matching on a KD-tree, and the point files (guide chapter 11).
# RANSAC and the fitting functors it uses live in Math (<vw/Math/RANSAC.h>, <vw/Math/Geometry.h>).
# Google Highway (libhwy-dev) dispatches the gradient row kernel of detail/GradientRows.cc.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
vw_add_module(InterestPoint PRIVATE_LIBRARIES PkgConfig::HWY)
