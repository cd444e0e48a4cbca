if(NOT LAPACK_FOUND)
  message(FATAL_ERROR "The Math module needs LAPACK (Debian: liblapack-dev or libopenblas-dev)")
endif()
vw_add_module(Math PRIVATE_LIBRARIES LAPACK::LAPACK)

# RANSAC's error loop: lets its square root and select vectorize (see RANSAC.cc).
set_source_files_properties(RANSAC.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
