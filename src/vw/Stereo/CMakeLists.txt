# Stereo: disparity maps, preprocessing filters, block correlators (reference, optimized,
# bit-image, pyramid), CorrelatorView, sub-pixel refinement, semi-global matching, and
# triangulation (guide chapter 12). Google Highway (libhwy-dev) dispatches the SIMD kernels.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
vw_add_module(Stereo PRIVATE_LIBRARIES PkgConfig::HWY)
# The sub-pixel kernels' loops vectorize only when comparisons may be if-converted (no FP
# trap is ever enabled; the results are the same bits).
set_source_files_properties(detail/SubpixelAffine.cc detail/SubpixelRefine.cc PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
