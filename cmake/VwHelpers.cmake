# Helpers that give every module, test suite, benchmark and fuzz target the same shape.

# vw_add_module(<Name> [LIBRARIES <other targets>...] [PRIVATE_LIBRARIES <targets>...])
# Builds library vw<Name> from src/vw/<Name>/*.cc, linked to the modules it builds on
# (VW_MODULE_DEPENDS_<Name>, top-level CMakeLists.txt), installs its public headers, and adds
# the GoogleTest suite in src/vw/<Name>/tests/ when tests are on, linked also to
# VW_MODULE_TEST_DEPENDS_<Name>. Headers under detail/ are the module's internals: compiled
# into the library, never installed.
function(vw_add_module name)
  cmake_parse_arguments(ARG "" "" "LIBRARIES;PRIVATE_LIBRARIES" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "vw_add_module(${name}): unknown arguments '${ARG_UNPARSED_ARGUMENTS}' "
      "(the modules it builds on are VW_MODULE_DEPENDS_${name} in the top-level CMakeLists.txt)")
  endif()
  set(target vw${name})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc"
                                      "${CMAKE_CURRENT_SOURCE_DIR}/detail/*.cc")
  file(GLOB headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.h")
  file(GLOB detail_headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/detail/*.h")
  add_library(${target} ${sources} ${headers} ${detail_headers})
  add_library(VisionWorkbench::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES
    EXPORT_NAME ${name}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}
    INSTALL_RPATH "$ORIGIN")   # the vw libraries it links sit beside it
  target_include_directories(${target} PUBLIC
    "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>"
    "$<BUILD_INTERFACE:${VW_GENERATED_INCLUDE_DIR}>"
    "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  target_compile_features(${target} PUBLIC cxx_std_20)
  foreach(dep IN LISTS VW_MODULE_DEPENDS_${name})
    target_link_libraries(${target} PUBLIC vw${dep})
  endforeach()
  target_link_libraries(${target} PUBLIC ${ARG_LIBRARIES} PRIVATE ${ARG_PRIVATE_LIBRARIES})
  install(TARGETS ${target} EXPORT VisionWorkbenchTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vw/${name})
  set_property(GLOBAL APPEND PROPERTY VW_BUILT_MODULES ${name})
  set_property(GLOBAL APPEND PROPERTY VW_PUBLIC_HEADERS ${headers})
  set_property(GLOBAL PROPERTY VW_PUBLIC_HEADERS_${name} ${headers})
  if(VW_BUILD_TESTS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/tests")
    vw_add_test_suite(${name})
  endif()
endfunction()

# vw_add_test_suite(<Module>): one GoogleTest executable per file of tests/ (so a test file
# builds and links on its own), vw<Module>_<File>, all sharing one precompiled header, and
# the umbrella target vw<Module>Tests that builds them all. Tests are registered one by one
# with CTest. Files holding suites whose names end in "Concurrency" also register those
# suites as one test labelled "concurrency", built by the target vwConcurrencyTests: the
# tsan preset builds and runs just those.
function(vw_add_test_suite module)
  file(GLOB test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cc")
  add_custom_target(vw${module}Tests)
  set(pch_owner "")
  foreach(source IN LISTS test_sources)
    get_filename_component(stem "${source}" NAME_WE)
    set(target vw${module}_${stem})
    # Test<Name>OpenCV.cc compares with OpenCV, the peer: built only when it is installed.
    if(stem MATCHES "OpenCV$" AND NOT OpenCV_FOUND)
      continue()
    endif()
    add_executable(${target} ${source})
    target_compile_options(${target} PRIVATE ${VW_TEST_COMPILE_OPTIONS})
    add_dependencies(vw${module}Tests ${target})
    target_link_libraries(${target} PRIVATE vw${module} GTest::gtest GTest::gtest_main GTest::gmock)
    foreach(dep IN LISTS VW_MODULE_TEST_DEPENDS_${module})
      target_link_libraries(${target} PRIVATE vw${dep})
    endforeach()
    if(stem MATCHES "OpenCV$")
      target_link_libraries(${target} PRIVATE ${OpenCV_LIBS})
      target_include_directories(${target} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    endif()
    target_compile_definitions(${target} PRIVATE
      VW_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests"
      VW_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
      VW_TEST_DATA_DIR="${VW_TEST_DATA_DIR}")
    if(pch_owner)
      target_precompile_headers(${target} REUSE_FROM ${pch_owner})
    else()
      target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <string> <vector> <sstream>)
      set(pch_owner ${target})
    endif()
    gtest_discover_tests(${target}
      WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
      DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS "${module}"
                 ENVIRONMENT "VW_CONFIG_FILE=${CMAKE_CURRENT_BINARY_DIR}/no-vwrc-in-tests")
    file(STRINGS "${source}" hits REGEX "TEST(_F)?\\([A-Za-z0-9_]*Concurrency,")
    if(hits)
      add_dependencies(vwConcurrencyTests ${target})
      add_test(NAME ${module}.${stem}.concurrency COMMAND ${target} --gtest_filter=*Concurrency.*)
      set_tests_properties(${module}.${stem}.concurrency PROPERTIES LABELS "concurrency"
        ENVIRONMENT "VW_CONFIG_FILE=${CMAKE_CURRENT_BINARY_DIR}/no-vwrc-in-tests"
        WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    endif()
  endforeach()
  # Must-not-compile tests: what the type system must reject.
  file(GLOB compile_fail_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/compile_fail/*.cc")
  foreach(source IN LISTS compile_fail_sources)
    get_filename_component(stem "${source}" NAME_WE)
    vw_add_compile_fail_test(${module}.compile_fail.${stem} "${source}" vw${module})
  endforeach()
endfunction()

# vw_add_compile_fail_test(<name> <source> <library target>), for each tests/compile_fail/*.cc
# of a module: the source must compile with
# -DVW_COMPILE_FAIL_CONTROL and must NOT compile without it, so the test cannot pass merely
# because the file is broken.
function(vw_add_compile_fail_test name source lib)
  set(cmd ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only
      -I${PROJECT_SOURCE_DIR}/src -I${VW_GENERATED_INCLUDE_DIR} ${source})
  add_test(NAME ${name}.control COMMAND ${cmd} -DVW_COMPILE_FAIL_CONTROL)
  add_test(NAME ${name}.rejected COMMAND ${cmd})
  set_tests_properties(${name}.rejected PROPERTIES WILL_FAIL TRUE LABELS "compile-fail")
  set_tests_properties(${name}.control PROPERTIES LABELS "compile-fail")
endfunction()

# vw_add_benchmark(<name> <sources>... LIBRARIES <targets>...)
function(vw_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${ARG_LIBRARIES})
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/bench")  # BenchRatio.h
  target_compile_options(${name} PRIVATE -O3)
endfunction()

# vw_add_opencv_benchmarks(<prefix> LIBRARIES <targets>...): one benchmark program
# <prefix>_<name> per Bench<Name>.cc of the calling folder, linked with OpenCV (the peer,
# found by the caller) and given VW_TEST_DATA_DIR for the real images.
function(vw_add_opencv_benchmarks prefix)
  cmake_parse_arguments(ARG "" "" "LIBRARIES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Bench*.cc")
  foreach(source IN LISTS sources)
    get_filename_component(stem "${source}" NAME_WE)
    string(REGEX REPLACE "^Bench" "" name "${stem}")
    string(TOLOWER "${name}" name)
    vw_add_benchmark(${prefix}_${name} ${source} LIBRARIES ${ARG_LIBRARIES} ${OpenCV_LIBS})
    target_include_directories(${prefix}_${name} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_compile_definitions(${prefix}_${name} PRIVATE VW_TEST_DATA_DIR="${VW_TEST_DATA_DIR}")
  endforeach()
endfunction()

# vw_add_fuzzer(<name> <source> CORPUS <dir> LIBRARIES <targets>...)
# With VW_BUILD_FUZZERS (clang) it is a libFuzzer binary; otherwise it is built with a small
# driver and registered as a CTest test that replays the committed corpus.
function(vw_add_fuzzer name source)
  cmake_parse_arguments(ARG "" "CORPUS" "LIBRARIES" ${ARGN})
  if(VW_BUILD_FUZZERS)
    add_executable(${name} ${source} "${PROJECT_SOURCE_DIR}/fuzz/LeakSuppressions.cc")
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} ${source} "${PROJECT_SOURCE_DIR}/fuzz/ReplayCorpusMain.cc"
                   "${PROJECT_SOURCE_DIR}/fuzz/LeakSuppressions.cc")
    if(VW_BUILD_TESTS)
      add_test(NAME fuzz.${name}.corpus COMMAND ${name} "${ARG_CORPUS}")
      set_tests_properties(fuzz.${name}.corpus PROPERTIES LABELS "fuzz")
    endif()
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES})
endfunction()
