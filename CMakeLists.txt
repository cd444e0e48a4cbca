# Vision Workbench: top-level build. Modules are a ladder (Core -> Math -> Image -> ...);
# each lives in src/vw/<Module>/ and is one library target, vw<Module>.
cmake_minimum_required(VERSION 3.22)
project(VisionWorkbench VERSION 3.0.0 LANGUAGES C CXX
        DESCRIPTION "A template-based image processing and machine-vision library")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

# Relocatable installs: installed programs find the libraries through $ORIGIN/<bin-to-lib>,
# and each library finds the ones it links through $ORIGIN (vw_add_module), so a prefix
# works wherever it is put, and after it is moved, with no LD_LIBRARY_PATH. (Debian's linker
# writes DT_RUNPATH, which is not inherited: every library needs its own.)
file(RELATIVE_PATH VW_BIN_TO_LIB "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
set(CMAKE_INSTALL_RPATH "$ORIGIN/${VW_BIN_TO_LIB}")

# ---- Options ----------------------------------------------------------------
option(BUILD_SHARED_LIBS    "Build shared libraries" ON)
option(VW_BUILD_TESTS       "Build the GoogleTest suites" ON)
option(VW_BUILD_BENCHMARKS  "Build the Google Benchmark programs in bench/" ON)
option(VW_BUILD_HEADER_TESTS "With the tests, compile every public header alone (tests/headers)" ON)
option(VW_BUILD_EXAMPLES    "Build the programs in examples/" ON)
option(VW_BUILD_TOOLS       "Build the command-line tools in src/vw/tools/" ON)
option(VW_BUILD_FUZZERS     "Build libFuzzer targets (needs clang); otherwise the fuzz targets run as corpus tests" OFF)
option(VW_ENABLE_EXCEPTIONS "vw_throw throws C++ exceptions (otherwise it prints and aborts)" ON)
option(VW_NATIVE_ARCH       "Compile the programs (not the libraries) with -march=native" OFF)
set(VW_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address,undefined' or 'thread'")
set(VW_TEST_COMPILE_OPTIONS "" CACHE STRING "Extra compile options of the test suites (the asan preset: -O0)")
# Images from Debian packages for the tests that read real files made by other software
# (scripts/setup.sh fetches them); those tests skip, saying so, when the folder is missing.
set(VW_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/testdata/debian" CACHE PATH "Real images for the tests")
set(VW_DEBUG_LEVEL "" CACHE STRING "VW_DEBUG_LEVEL; empty means 0 with NDEBUG, else 1")

# Module switches (chapter 2.4's --enable-module-foo), bottom-up, and the modules each one
# builds on (VW_MODULE_DEPENDS_<Name>, its libraries' direct dependencies). Camera's tests
# also read images through FileIO (VW_MODULE_TEST_DEPENDS_Camera).
set(VW_ALL_MODULES Core Math Image FileIO Camera InterestPoint Stereo)
set(VW_MODULE_DEPENDS_Core "")
set(VW_MODULE_DEPENDS_Math Core)
set(VW_MODULE_DEPENDS_Image Math)
set(VW_MODULE_DEPENDS_FileIO Image)
set(VW_MODULE_DEPENDS_Camera Image)
set(VW_MODULE_TEST_DEPENDS_Camera FileIO)
set(VW_MODULE_DEPENDS_InterestPoint FileIO)   # point files are written atomically; PCA reads EXR
set(VW_MODULE_DEPENDS_Stereo InterestPoint Camera)   # correlate pre-aligns with match files; StereoModel triangulates
foreach(module IN LISTS VW_ALL_MODULES)
  string(TOUPPER "${module}" upper)
  option(VW_ENABLE_MODULE_${upper} "Build the ${module} module" ON)
  if(VW_ENABLE_MODULE_${upper})   # VW_HAVE_MODULE_<NAME> in <vw/config.h>
    string(APPEND VW_MODULE_DEFINES "#define VW_HAVE_MODULE_${upper} 1\n")
  else()
    string(APPEND VW_MODULE_DEFINES "#define VW_HAVE_MODULE_${upper} 0\n")
  endif()
endforeach()
include(VwModuleLadder)
vw_check_module_ladder()

include(VwCompilerFlags)
include(VwDependencies)
include(VwHelpers)

# ---- Generated configuration header ---------------------------------------------
set(VW_GENERATED_INCLUDE_DIR "${CMAKE_CURRENT_BINARY_DIR}/include")
configure_file(cmake/config.h.in "${VW_GENERATED_INCLUDE_DIR}/vw/config.h" @ONLY)
install(FILES "${VW_GENERATED_INCLUDE_DIR}/vw/config.h" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vw)

if(VW_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  add_custom_target(vwConcurrencyTests)  # the test programs holding *Concurrency suites
endif()

# ---- Modules -----------------------------------------------------------------------
add_subdirectory(src/vw)

# ---- Umbrella target, package files -----------------------------------------------
include(VwPackage)

if(VW_BUILD_TOOLS)
  if(EXISTS "${PROJECT_SOURCE_DIR}/src/vw/tools/CMakeLists.txt")
    add_subdirectory(src/vw/tools)
  endif()
endif()
if(VW_BUILD_EXAMPLES AND TARGET vwFileIO AND TARGET vwCamera)   # the examples use every module
  add_subdirectory(examples)
endif()
if(VW_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(fuzz)
if(VW_BUILD_TESTS)
  add_subdirectory(tests)
endif()

include(VwSummary)
