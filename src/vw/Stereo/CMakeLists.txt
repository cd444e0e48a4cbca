# Stereo: disparity maps, preprocessing filters, block correlators (reference, optimized,
# bit-image, pyramid), CorrelatorView, sub-pixel refinement, semi-global matching, and
# triangulation (guide chapter 12). Google Highway (libhwy-dev) dispatches the SIMD kernels.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
vw_add_module(Stereo PRIVATE_LIBRARIES PkgConfig::HWY)
