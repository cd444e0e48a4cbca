if(NOT LAPACK_FOUND)
  message(FATAL_ERROR "The Math module needs LAPACK (Debian: liblapack-dev or libopenblas-dev)")
endif()
vw_add_module(Math DEPENDS Core PRIVATE_LIBRARIES LAPACK::LAPACK)

