# Warnings, sanitizers and architecture flags shared by every target of this project.
add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)
# No contraction of a * b + c into one fused multiply-add: GCC contracts where it pleases
# (the vector body of a loop, not its scalar tail), so with FMA (-march=native) a pixel would
# depend on the tile it fell in. Results identical for any tile size and thread count is a
# promise of the rasterizer (docs/how-it-works.md); the -O3 test run checks it.
add_compile_options(-ffp-contract=off)

# -march=native reaches the project's programs only (tests, tools, examples, benchmarks),
# never the libraries: their SIMD kernels are compiled for every instruction set and picked at
# run time (src/vw/Image/kernels/, docs/how-it-works.md "Where SIMD lives"), so a library
# built here runs on any CPU of its architecture, at the same speed as a native build.
if(VW_NATIVE_ARCH)
  add_compile_options("$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-march=native>")
endif()

if(VW_SANITIZE)
  set(_vw_san_flags -fsanitize=${VW_SANITIZE} -fno-omit-frame-pointer)
  if(VW_SANITIZE MATCHES "undefined")
    list(APPEND _vw_san_flags -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(${_vw_san_flags})
  add_link_options(${_vw_san_flags})
  # The install test hands the same flags to the outside program it builds.
  string(REPLACE ";" " " VW_SANITIZE_FLAGS "${_vw_san_flags}")
endif()

if(VW_DEBUG_LEVEL STREQUAL "")
  set(VW_DEBUG_LEVEL_DEFINE "")
else()
  set(VW_DEBUG_LEVEL_DEFINE "#ifndef VW_DEBUG_LEVEL\n#define VW_DEBUG_LEVEL ${VW_DEBUG_LEVEL}\n#endif")
endif()

# Fuzz builds instrument every library for coverage, not only the fuzz executables.
if(VW_BUILD_FUZZERS)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
