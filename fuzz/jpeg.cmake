# Fuzz target of the JPEG driver (src/vw/FileIO/DiskImageResourceJPEG.h).
vw_add_fuzzer(fuzz_jpeg ${CMAKE_CURRENT_LIST_DIR}/FuzzJPEG.cc
  CORPUS ${VW_FUZZ_CORPUS}/jpeg LIBRARIES vwFileIO)
