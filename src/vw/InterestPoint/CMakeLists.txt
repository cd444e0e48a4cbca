# InterestPoint: interest point detection (scale spaces, Harris and LoG measures, the
# detectors), descriptors, matching on a KD-tree, and the point files (guide chapter 11).
# RANSAC and the fitting functors it uses live in Math (<vw/Math/RANSAC.h>, <vw/Math/Geometry.h>).
# Google Highway (libhwy-dev) dispatches the brute-force matcher's distance kernel
# (detail/NearestTwo.cc) and the scale space's gradient and extrema row kernels
# (detail/GradientRows.cc) to the CPU's SIMD, as Image does for its row kernels.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
vw_add_module(InterestPoint PRIVATE_LIBRARIES PkgConfig::HWY)
# The gradient loops vectorize only when the square root sets no errno (its argument is
# never negative) and comparisons may be if-converted (nothing here reads FP exceptions).
set_source_files_properties(InterestKernels.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
