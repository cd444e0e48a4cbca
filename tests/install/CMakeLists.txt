# Installs this build into a scratch prefix and builds a tiny outside program against it,
# once through find_package(VisionWorkbench) and once through pkg-config (vw.pc).
add_test(NAME install.find_package_and_pkg_config
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCXX=${CMAKE_CXX_COMPILER}
    -DEXTRA_FLAGS=${VW_SANITIZE_FLAGS}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/RunInstallTest.cmake)
set_tests_properties(install.find_package_and_pkg_config PROPERTIES LABELS "install" TIMEOUT 600)
