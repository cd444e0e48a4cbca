# FFTW3 (Debian libfftw3-dev, float and double) backs <vw/Image/FFT.h>; Google Highway
# (libhwy-dev) dispatches the row kernels of kernels/ (RowKernels.h) to the CPU's SIMD.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3f fftw3)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
vw_add_module(Image PRIVATE_LIBRARIES PkgConfig::FFTW3 PkgConfig::HWY)

# The kernels: each file is compiled once per instruction set of kernels/HwyTargets.h.
# -ffp-contract=off is global (VwCompilerFlags.cmake) and repeated here because the kernels'
# promise of identical pixels on every instruction set depends on it.
file(GLOB _vw_kernel_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/kernels/*.cc")
target_sources(vwImage PRIVATE ${_vw_kernel_sources} kernels/HwyTargets.h)
set_source_files_properties(${_vw_kernel_sources} PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")

# TestKernelFlags links the same image work compiled twice: with -march=native and for the
# architecture's baseline (named on x86-64, where -march=native may come from VW_NATIVE_ARCH).
if(TARGET vwImage_TestKernelFlags)
  set(_vw_probe_dir "${CMAKE_CURRENT_SOURCE_DIR}/tests/flags")
  target_sources(vwImage_TestKernelFlags PRIVATE "${_vw_probe_dir}/ProbeNative.cc" "${_vw_probe_dir}/ProbePortable.cc")
  set(_vw_baseline "")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    set(_vw_baseline "-march=x86-64;-mtune=generic")
  endif()
  set_source_files_properties("${_vw_probe_dir}/ProbeNative.cc" PROPERTIES
    COMPILE_OPTIONS "-march=native" SKIP_PRECOMPILE_HEADERS ON)
  set_source_files_properties("${_vw_probe_dir}/ProbePortable.cc" PROPERTIES
    COMPILE_OPTIONS "${_vw_baseline}" SKIP_PRECOMPILE_HEADERS ON)
endif()
