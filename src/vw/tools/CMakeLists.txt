# Command-line tools. Each is one program, vw<name>.cc -> <name>, on Boost.Program_options
# and the shared option and message handling of ToolCommon.
if(NOT Boost_FOUND)
  message(STATUS "Boost program_options not found: the command-line tools are not built")
  return()
endif()
add_library(vwToolCommon STATIC ToolCommon.cc ToolCommon.h)
target_link_libraries(vwToolCommon PUBLIC vwCore Boost::program_options)

function(vw_add_tool name)
  cmake_parse_arguments(ARG "" "" "LIBRARIES" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE vwToolCommon ${ARG_LIBRARIES})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

if(TARGET vwFileIO)
  vw_add_tool(vwconvert LIBRARIES vwFileIO)
endif()

# The tools' tests run the programs as a user would and check the files they write.
if(VW_BUILD_TESTS AND TARGET vwconvert)
  add_executable(vwtools_TestVwconvert tests/TestVwconvert.cc)
  target_link_libraries(vwtools_TestVwconvert PRIVATE vwFileIO GTest::gtest GTest::gtest_main)
  target_compile_definitions(vwtools_TestVwconvert PRIVATE VWCONVERT="$<TARGET_FILE:vwconvert>")
  add_dependencies(vwtools_TestVwconvert vwconvert)
  gtest_discover_tests(vwtools_TestVwconvert DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "tools" ENVIRONMENT "VW_CONFIG_FILE=${CMAKE_CURRENT_BINARY_DIR}/no-vwrc-in-tests")
endif()
