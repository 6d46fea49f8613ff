# `cmake --install build --prefix P` (README, "Install"): the gannet program, the libraries, the
# public headers, the data files and the CMake package, so that another project finds gannet with
# find_package(gannet) and links gannet::cli, gannet::cases, ... (examples/custom_target/).
include(CMakePackageConfigHelpers)

# The libraries, as gannet::<module>; gannet_warnings only as the link-only item of the static
# libraries (its options are not passed on).
set(GANNET_LIBRARIES gannet_common gannet_fluid gannet_structure gannet_coupling gannet_postproc
  gannet_cases gannet_validation gannet_cli)
foreach(lib IN LISTS GANNET_LIBRARIES)
  string(REPLACE "gannet_" "" name ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${name})
endforeach()
set_target_properties(gannet_warnings PROPERTIES EXPORT_NAME warnings)
install(TARGETS gannet ${GANNET_LIBRARIES} gannet_warnings EXPORT gannetTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

# The headers of every module, and the generated ones they include, under include/gannet/ so
# that `#include "cases/target_registry.hpp"` reads as in the tree.
foreach(module common fluid structure coupling postproc cases validation cli)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gannet/${module}
    FILES_MATCHING PATTERN "*.hpp" PATTERN "plots" EXCLUDE PATTERN "targets" EXCLUDE)
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/cases/generated/cases/default_case.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gannet/cases)
install(FILES ${PROJECT_BINARY_DIR}/validation/generated/validation/build.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gannet/validation)

# The case files, as examples to run from the install.
file(GLOB GANNET_CASE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cases/*.toml)
install(FILES ${GANNET_CASE_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/gannet/cases)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/CITATION.cff
  DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/gannet)

set(GANNET_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/gannet)
install(EXPORT gannetTargets NAMESPACE gannet:: DESTINATION ${GANNET_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gannetConfig.cmake.in
  ${PROJECT_BINARY_DIR}/gannetConfig.cmake INSTALL_DESTINATION ${GANNET_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gannetConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gannetConfig.cmake
  ${PROJECT_BINARY_DIR}/gannetConfigVersion.cmake ${PROJECT_SOURCE_DIR}/cmake/FindSuiteSparse.cmake
  DESTINATION ${GANNET_CMAKE_DIR})
