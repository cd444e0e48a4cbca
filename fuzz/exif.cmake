# Fuzz target of the EXIF reader (src/vw/Camera/ExifData.h, Exif.h): the bytes as an EXIF
# block in memory, as a file (JPEG or TIFF by its first bytes), and wrapped in a JPEG APP1.
vw_add_fuzzer(fuzz_exif ${CMAKE_CURRENT_LIST_DIR}/FuzzExif.cc
  CORPUS ${VW_FUZZ_CORPUS}/exif LIBRARIES vwCamera)
