# FileIO: image files on disk (DiskImageResource and its drivers, read_image/write_image).
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
vw_add_module(FileIO DEPENDS Image PRIVATE_LIBRARIES PNG::PNG JPEG::JPEG)
# The PNG test writes palette images with libpng directly.
if(TARGET vwFileIO_TestPNG)
  target_link_libraries(vwFileIO_TestPNG PRIVATE PNG::PNG)
endif()
