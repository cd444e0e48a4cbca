# Header tests, one program per module, vwHeaders_<Module> (all built by vwHeaderTests):
# every public header of the module compiles on its own, as the first include of a
# translation unit (and twice), and the program links. Each sees only an include tree of
# its module and the modules below it (VW_MODULE_DEPENDS_*) and links only their libraries,
# so a header that reaches up the ladder (an Image header including a FileIO one) fails.
# <vw/vw.h> and any other top-level header that belongs to no module build in vwHeaders_all,
# against everything.
add_custom_target(vwHeaderTests ALL)
get_property(_vw_modules GLOBAL PROPERTY VW_BUILT_MODULES)
file(GLOB _vw_top "${PROJECT_SOURCE_DIR}/src/vw/*.h")
set(_vw_core_top FundamentalTypes.h TypeDeduction.h)   # Core's, though not in Core/

# _vw_header_program(<suffix> <include dir> <headers> <library targets>)
function(_vw_header_program suffix include_dir headers libraries)
  set(sources "")
  foreach(header IN LISTS headers)
    file(RELATIVE_PATH rel "${PROJECT_SOURCE_DIR}/src" "${header}")
    string(MAKE_C_IDENTIFIER "${rel}" id)
    set(out "${CMAKE_CURRENT_BINARY_DIR}/${suffix}/${id}.cc")
    file(CONFIGURE OUTPUT "${out}" CONTENT "#include <${rel}>\n#include <${rel}>  // and twice\n")
    list(APPEND sources "${out}")
  endforeach()
  set(main "${CMAKE_CURRENT_BINARY_DIR}/${suffix}/main.cc")
  file(CONFIGURE OUTPUT "${main}" CONTENT "int main() { return 0; }\n")
  set(target vwHeaders_${suffix})
  add_executable(${target} ${sources} "${main}")
  target_compile_options(${target} PRIVATE ${VW_TEST_COMPILE_OPTIONS})
  add_dependencies(vwHeaderTests ${target})
  target_include_directories(${target} PRIVATE "${include_dir}")
  # The libraries' files, not their targets, whose usage requirements would add src/.
  foreach(lib IN LISTS libraries)
    target_link_libraries(${target} PRIVATE "$<TARGET_FILE:${lib}>")
    add_dependencies(${target} ${lib})
  endforeach()
  target_link_libraries(${target} PRIVATE Threads::Threads)
endfunction()

foreach(module IN LISTS _vw_modules)
  vw_module_closure(${module} allowed)
  # The include tree: vw/<X>/ and vw/<X>.h for each allowed module X, Core's top-level
  # headers and the generated config.h, as links into the source tree.
  set(tree "${CMAKE_CURRENT_BINARY_DIR}/include-${module}")
  file(REMOVE_RECURSE "${tree}")
  file(MAKE_DIRECTORY "${tree}/vw")
  set(links "${VW_GENERATED_INCLUDE_DIR}/vw/config.h")
  foreach(name IN LISTS _vw_core_top)
    list(APPEND links "${PROJECT_SOURCE_DIR}/src/vw/${name}")
  endforeach()
  set(headers "")
  set(libraries "")
  foreach(x IN LISTS allowed)
    list(APPEND links "${PROJECT_SOURCE_DIR}/src/vw/${x}")
    if(EXISTS "${PROJECT_SOURCE_DIR}/src/vw/${x}.h")
      list(APPEND links "${PROJECT_SOURCE_DIR}/src/vw/${x}.h")
    endif()
    list(APPEND libraries vw${x})
  endforeach()
  foreach(link IN LISTS links)
    get_filename_component(name "${link}" NAME)
    file(CREATE_LINK "${link}" "${tree}/vw/${name}" SYMBOLIC)
  endforeach()
  get_property(headers GLOBAL PROPERTY VW_PUBLIC_HEADERS_${module})
  if(EXISTS "${PROJECT_SOURCE_DIR}/src/vw/${module}.h")
    list(APPEND headers "${PROJECT_SOURCE_DIR}/src/vw/${module}.h")
  endif()
  if(module STREQUAL "Core")
    foreach(name IN LISTS _vw_core_top)
      list(APPEND headers "${PROJECT_SOURCE_DIR}/src/vw/${name}")
    endforeach()
  endif()
  _vw_header_program(${module} "${tree}" "${headers}" "${libraries}")
endforeach()

# Top-level headers of no module: against the whole source tree and every library.
set(rest "")
foreach(header IN LISTS _vw_top)
  get_filename_component(name "${header}" NAME)
  get_filename_component(stem "${header}" NAME_WE)
  if(NOT stem IN_LIST VW_ALL_MODULES AND NOT name IN_LIST _vw_core_top)
    list(APPEND rest "${header}")
  endif()
endforeach()
set(all_libraries "")
foreach(module IN LISTS _vw_modules)
  list(APPEND all_libraries vw${module})
endforeach()
_vw_header_program(all "${PROJECT_SOURCE_DIR}/src;${VW_GENERATED_INCLUDE_DIR}" "${rest}" "${all_libraries}")

# The include trees themselves: through Image's, an Image header compiles, and a FileIO
# header is not found (the compiler must say so: no other failure passes).
if("Image" IN_LIST _vw_modules AND "FileIO" IN_LIST _vw_modules)
  foreach(pair "control;vw/Image/ImageView.h" "upward_include_rejected;vw/FileIO/ReadWrite.h")
    list(GET pair 0 name)
    list(GET pair 1 header)
    set(source "${CMAKE_CURRENT_BINARY_DIR}/ladder_${name}.cc")
    file(CONFIGURE OUTPUT "${source}" CONTENT "#include <${header}>\n")
    add_test(NAME headers.ladder.${name} COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only
             -I${CMAKE_CURRENT_BINARY_DIR}/include-Image "${source}")
    set_tests_properties(headers.ladder.${name} PROPERTIES LABELS "headers")
  endforeach()
  set_tests_properties(headers.ladder.upward_include_rejected PROPERTIES
    PASS_REGULAR_EXPRESSION "vw/FileIO/ReadWrite.h: No such file or directory")
endif()
