# The modules, bottom-up; each folder's CMakeLists.txt calls vw_add_module().
foreach(module IN LISTS VW_ALL_MODULES)
  string(TOUPPER "${module}" upper)
  if(VW_ENABLE_MODULE_${upper})
    add_subdirectory(${module})
  endif()
endforeach()
