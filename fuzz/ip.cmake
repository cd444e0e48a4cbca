# Fuzz targets of the interest point file readers (src/vw/InterestPoint/InterestData.h): the
# parsers take the bytes from memory (detail/PointFiles.h).
if(TARGET vwInterestPoint)
  vw_add_fuzzer(fuzz_vwip ${CMAKE_CURRENT_LIST_DIR}/FuzzIPFile.cc
    CORPUS ${VW_FUZZ_CORPUS}/vwip LIBRARIES vwInterestPoint)
  vw_add_fuzzer(fuzz_match ${CMAKE_CURRENT_LIST_DIR}/FuzzMatchFile.cc
    CORPUS ${VW_FUZZ_CORPUS}/match LIBRARIES vwInterestPoint)
  vw_add_fuzzer(fuzz_key ${CMAKE_CURRENT_LIST_DIR}/FuzzKeyFile.cc
    CORPUS ${VW_FUZZ_CORPUS}/key LIBRARIES vwInterestPoint)
endif()
