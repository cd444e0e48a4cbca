# Fuzz target of the JPEG driver (src/vw/FileIO/DiskImageResourceJPEG.h).
vw_add_fuzzer(fuzz_jpeg ${CMAKE_CURRENT_LIST_DIR}/FuzzImageFile.cc
  CORPUS ${VW_FUZZ_CORPUS}/jpeg LIBRARIES vwFileIO)
target_compile_definitions(fuzz_jpeg PRIVATE VW_FUZZ_EXTENSION=".jpg")
