# Fuzz target of the pinhole camera file reader (src/vw/Camera/PinholeModel.h).
vw_add_fuzzer(fuzz_pinhole ${CMAKE_CURRENT_LIST_DIR}/FuzzPinholeFile.cc
  CORPUS ${VW_FUZZ_CORPUS}/pinhole LIBRARIES vwCamera)
