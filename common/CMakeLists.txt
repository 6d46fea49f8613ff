add_library(gannet_common STATIC error.cpp atomic_file.cpp append_file.cpp stop_signal.cpp
  subprocess.cpp jobs.cpp version.cpp)
target_include_directories(gannet_common
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/gannet>
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The headers need C++20, in gannet and in a project that uses the installed package.
target_compile_features(gannet_common PUBLIC cxx_std_20)
target_link_libraries(gannet_common PUBLIC fmt::fmt PRIVATE gannet_warnings)
target_compile_definitions(gannet_common PRIVATE GANNET_VERSION="${PROJECT_VERSION}")

# The git commit, read at every build (cmake/commit.cmake) into a header that only version.cpp
# includes, so that a commit recompiles that one file.
set(GANNET_COMMIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/common/commit.hpp)
add_custom_target(gannet_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${GANNET_COMMIT_HEADER}
    -P ${PROJECT_SOURCE_DIR}/cmake/commit.cmake
  BYPRODUCTS ${GANNET_COMMIT_HEADER}
  COMMENT "Reading the git commit"
  VERBATIM)
add_dependencies(gannet_common gannet_commit)
