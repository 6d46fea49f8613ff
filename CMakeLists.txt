cmake_minimum_required(VERSION 3.20)
project(gannet VERSION 0.1.0 LANGUAGES CXX)

# gannet: PFEM bird-strike fluid-structure coupling testbed (see README.md and docs/design.md).
# The build type is never forced here: scripts/demo and scripts/test ask for Release.

option(GANNET_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GANNET_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(GANNET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GANNET_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies GANNET_SANITIZE)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

include(GannetDependencies)

add_library(gannet_warnings INTERFACE)
target_compile_options(gannet_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
if(GANNET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GANNET_FUZZ needs clang (libFuzzer): configure with "
      "-DCMAKE_CXX_COMPILER=clang++ (Debian: apt-get install clang libclang-rt-14-dev)")
  endif()
  set(GANNET_SANITIZE ON)
  target_compile_options(gannet_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()
if(GANNET_SANITIZE)
  # Every finding stops the program (the tests fail on it), none is only printed.
  target_compile_options(gannet_warnings INTERFACE -fsanitize=address,undefined
    -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(gannet_warnings INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(common)
add_subdirectory(fluid)
add_subdirectory(structure)
add_subdirectory(coupling)
add_subdirectory(postproc)
add_subdirectory(cases)
add_subdirectory(validation)

if(GANNET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GANNET_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GANNET_FUZZ)
  add_subdirectory(fuzz)
endif()
