cmake_minimum_required(VERSION 3.20)
project(gannet VERSION 0.1.0 LANGUAGES CXX)

# gannet: PFEM bird-strike fluid-structure coupling testbed (see README.md and docs/design.md).
# The build type is never forced here: scripts/demo and scripts/test ask for Release.

option(GANNET_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GANNET_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(GANNET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GANNET_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies GANNET_SANITIZE)" OFF)
option(GANNET_BUILD_PYTHON "Build the Python module gannet in python/ (pybind11, NumPy)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries go into the Python module (a shared object) as well as into the programs. Calls
# between gannet's own functions are not interposed, so they stay as fast as without -fPIC.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
# Where `cmake --install` puts each part (README, "Install"): bin/, lib/, include/gannet/,
# share/gannet/, and the package files in lib/cmake/gannet/.
include(GNUInstallDirs)
# The program is build/bin/gannet, its data files build/share/gannet/ (common/version.hpp,
# data_dir): the same layout as an install, so that both find them from the program's path.
set(GANNET_BIN_DIR ${PROJECT_BINARY_DIR}/bin)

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

if(GANNET_BUILD_TESTS)
  enable_testing()  # before python/, which adds its pytest run
endif()
add_subdirectory(common)
add_subdirectory(fluid)
add_subdirectory(structure)
add_subdirectory(coupling)
add_subdirectory(postproc)
add_subdirectory(cases)
add_subdirectory(validation)
add_subdirectory(cli)
if(GANNET_BUILD_PYTHON)
  add_subdirectory(python)
endif()
include(GannetInstall)

if(GANNET_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(GANNET_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GANNET_FUZZ)
  add_subdirectory(fuzz)
endif()
