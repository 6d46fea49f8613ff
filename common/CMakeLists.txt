add_library(gannet_common STATIC error.cpp atomic_file.cpp append_file.cpp stop_signal.cpp
  subprocess.cpp jobs.cpp version.cpp)
target_include_directories(gannet_common PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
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
