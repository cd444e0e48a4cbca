# Camera: camera models (pinhole with lens distortion, CAHV, CAHVOR(E), linescan), camera
# transforms and linearization, Bayer demosaicing, EXIF. The library is built on Image (and
# below); only its tests read real images through FileIO (VW_MODULE_TEST_DEPENDS_Camera).
# Google Highway (Debian libhwy-dev) vectorizes the demosaicing kernels of BayerFilter.cc,
# dispatched at run time to the CPU's widest SIMD.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
vw_add_module(Camera PRIVATE_LIBRARIES PkgConfig::HWY)
# TestBayerFilter runs the kernels on each instruction set (hwy::SetSupportedTargetsForTest).
if(TARGET vwCamera_TestBayerFilter)
  # The library only: its usage flags (-DHWY_SHARED_DEFINE) would not match the shared PCH.
  target_link_libraries(vwCamera_TestBayerFilter PRIVATE ${HWY_LINK_LIBRARIES})
endif()
