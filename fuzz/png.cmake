# Fuzz target of the PNG driver (src/vw/FileIO/DiskImageResourcePNG.h).
vw_add_fuzzer(fuzz_png ${CMAKE_CURRENT_LIST_DIR}/FuzzImageFile.cc
  CORPUS ${VW_FUZZ_CORPUS}/png LIBRARIES vwFileIO)
target_compile_definitions(fuzz_png PRIVATE VW_FUZZ_EXTENSION=".png")
