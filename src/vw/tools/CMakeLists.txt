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
if(TARGET vwInterestPoint)
  # ipfind's detection, also run by ipmatch for images without a .vwip.
  add_library(vwInterestPointTool STATIC InterestPointTool.cc InterestPointTool.h)
  target_link_libraries(vwInterestPointTool PUBLIC vwInterestPoint Boost::program_options)
  vw_add_tool(ipfind LIBRARIES vwInterestPointTool)
  vw_add_tool(ipmatch LIBRARIES vwInterestPointTool)
endif()
if(TARGET vwStereo)
  vw_add_tool(correlate LIBRARIES vwStereo)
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
if(VW_BUILD_TESTS AND TARGET ipfind)
  # Runs ipfind and ipmatch as a user would; the graf1 -> graf3 pair is also run through
  # OpenCV's SIFT, the peer, in the same test when OpenCV is installed.
  add_executable(vwtools_TestInterestPointTools tests/TestInterestPointTools.cc)
  target_link_libraries(vwtools_TestInterestPointTools PRIVATE vwInterestPoint GTest::gtest GTest::gtest_main)
  target_compile_definitions(vwtools_TestInterestPointTools PRIVATE
    IPFIND="$<TARGET_FILE:ipfind>" IPMATCH="$<TARGET_FILE:ipmatch>" VW_TEST_DATA_DIR="${VW_TEST_DATA_DIR}")
  if(OpenCV_FOUND)
    target_link_libraries(vwtools_TestInterestPointTools PRIVATE ${OpenCV_LIBS})
    target_include_directories(vwtools_TestInterestPointTools SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_compile_definitions(vwtools_TestInterestPointTools PRIVATE VW_HAVE_OPENCV=1)
  endif()
  add_dependencies(vwtools_TestInterestPointTools ipfind ipmatch)
  gtest_discover_tests(vwtools_TestInterestPointTools DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "tools" ENVIRONMENT "VW_CONFIG_FILE=${CMAKE_CURRENT_BINARY_DIR}/no-vwrc-in-tests")
endif()
if(VW_BUILD_TESTS AND TARGET correlate)
  # Runs correlate on synthetic pairs of known shifts, with and without a match file.
  add_executable(vwtools_TestCorrelateTool tests/TestCorrelateTool.cc)
  target_link_libraries(vwtools_TestCorrelateTool PRIVATE vwStereo GTest::gtest GTest::gtest_main)
  target_compile_definitions(vwtools_TestCorrelateTool PRIVATE CORRELATE="$<TARGET_FILE:correlate>")
  add_dependencies(vwtools_TestCorrelateTool correlate)
  gtest_discover_tests(vwtools_TestCorrelateTool DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "tools" ENVIRONMENT "VW_CONFIG_FILE=${CMAKE_CURRENT_BINARY_DIR}/no-vwrc-in-tests")
endif()
