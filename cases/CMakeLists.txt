# gannet_cases: the case files (TOML), the scenario builder and the gannet command line.
file(GLOB GANNET_CASES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

# The target types of the case format: one registration file each in targets/, whose
# register_<file name>() the generated builtin_targets.cpp calls, in file-name order. Adding a
# file adds a type; nothing else lists them.
file(GLOB GANNET_TARGET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/targets/*.cpp)
set(GANNET_TARGET_DECLARATIONS "")
set(GANNET_TARGET_CALLS "")
foreach(src IN LISTS GANNET_TARGET_SOURCES)
  get_filename_component(stem ${src} NAME_WE)
  string(APPEND GANNET_TARGET_DECLARATIONS "void register_${stem}();\n")
  string(APPEND GANNET_TARGET_CALLS "  register_${stem}();\n")
endforeach()
configure_file(builtin_targets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cases/builtin_targets.cpp @ONLY)
list(APPEND GANNET_CASES_SOURCES ${GANNET_TARGET_SOURCES}
  ${CMAKE_CURRENT_BINARY_DIR}/generated/cases/builtin_targets.cpp)

# The default case of `gannet run` is compiled in, so the binary runs it from anywhere.
set(GANNET_DEFAULT_CASE ${CMAKE_CURRENT_SOURCE_DIR}/bird_leading_edge.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${GANNET_DEFAULT_CASE})
file(READ ${GANNET_DEFAULT_CASE} GANNET_DEFAULT_CASE_TEXT)
get_filename_component(GANNET_DEFAULT_CASE_NAME ${GANNET_DEFAULT_CASE} NAME)
configure_file(default_case.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cases/default_case.hpp @ONLY)

add_library(gannet_cases STATIC ${GANNET_CASES_SOURCES})
target_include_directories(gannet_cases PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
target_link_libraries(gannet_cases PUBLIC gannet_coupling gannet_postproc tomlplusplus::tomlplusplus
  PRIVATE gannet_warnings)

