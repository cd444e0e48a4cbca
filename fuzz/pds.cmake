# Fuzz targets of the PDS driver (src/vw/FileIO/DiskImageResourcePDS.h) and of its label
# parser alone (src/vw/FileIO/PDSLabel.h).
vw_add_fuzzer(fuzz_pds ${CMAKE_CURRENT_LIST_DIR}/FuzzImageFile.cc
  CORPUS ${VW_FUZZ_CORPUS}/pds LIBRARIES vwFileIO)
target_compile_definitions(fuzz_pds PRIVATE VW_FUZZ_EXTENSION=".img")
vw_add_fuzzer(fuzz_pds_label ${CMAKE_CURRENT_LIST_DIR}/FuzzPDSLabel.cc
  CORPUS ${VW_FUZZ_CORPUS}/pds_label LIBRARIES vwFileIO)
