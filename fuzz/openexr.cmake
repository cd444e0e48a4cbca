# Fuzz target of the OpenEXR driver (src/vw/FileIO/DiskImageResourceOpenEXR.h): the driver's
# own header checks, then OpenEXR's decoders (every compression the corpus has).
vw_add_fuzzer(fuzz_openexr ${CMAKE_CURRENT_LIST_DIR}/FuzzImageFile.cc
  CORPUS ${VW_FUZZ_CORPUS}/openexr LIBRARIES vwFileIO)
target_compile_definitions(fuzz_openexr PRIVATE VW_FUZZ_EXTENSION=".exr")
