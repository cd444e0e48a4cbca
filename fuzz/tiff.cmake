# Fuzz target of the TIFF driver (src/vw/FileIO/DiskImageResourceTIFF.h): its own source,
# which reads bounded regions block by block so that large declared images are decoded too.
vw_add_fuzzer(fuzz_tiff ${CMAKE_CURRENT_LIST_DIR}/FuzzTIFF.cc
  CORPUS ${VW_FUZZ_CORPUS}/tiff LIBRARIES vwFileIO)
