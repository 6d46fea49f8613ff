# One GoogleTest executable per tests/test_*.cpp; each links what it tests, and the helpers of
# tests/support/. A file named test_*_slow.cpp holds slow tests: they are labelled `slow`, which
# scripts/test leaves out (run them with `ctest --test-dir build -L slow`); the others are `unit`.
include(GoogleTest)
add_library(gannet_test_support STATIC support/support.cpp)
target_include_directories(gannet_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gannet_test_support PUBLIC GTest::gtest fmt::fmt PRIVATE gannet_warnings)
file(GLOB GANNET_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src IN LISTS GANNET_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # A module's tests link that module only, so they cannot tunnel through a boundary either.
  if(name MATCHES "^test_common")
    set(module gannet_common)
  elseif(name MATCHES "^test_fluid")
    set(module gannet_fluid)
  elseif(name MATCHES "^test_structure")
    set(module gannet_structure)
  elseif(name MATCHES "^test_coupling")
    set(module gannet_coupling)
  elseif(name MATCHES "^test_postproc")
    set(module gannet_postproc)
  elseif(name MATCHES "^test_validate")
    # The only test that links gannet_validation; besides it, only the gannet program does.
    set(module gannet_validation)
  else()
    set(module gannet_cases)
  endif()
  target_link_libraries(${name} PRIVATE ${module} gannet_test_support GTest::gtest_main gannet_warnings)
  target_compile_definitions(${name} PRIVATE
    GANNET_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GANNET_BINARY="$<TARGET_FILE:gannet>")
  add_dependencies(${name} gannet)
  if(name MATCHES "_slow$")
    set(label slow)
  else()
    set(label unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
endforeach()

# test_postproc reads the .vtu/.vtp files back with VTK's own readers.
if(TARGET test_postproc)
  target_link_libraries(test_postproc PRIVATE VTK::IOXML VTK::IOXMLParser VTK::CommonDataModel)
endif()
# test_render decodes the rendered PNG with VTK's reader.
if(TARGET test_render)
  target_link_libraries(test_render PRIVATE VTK::IOImage VTK::CommonCore VTK::CommonDataModel)
endif()
# test_case_fragment_ids reads the run's .vtu files back with VTK's reader.
if(TARGET test_case_fragment_ids)
  target_link_libraries(test_case_fragment_ids PRIVATE VTK::IOXML VTK::CommonDataModel)
endif()

# The installed package and a target type built outside the tree against it (tests/check_install.sh).
# Not under the sanitizers: the example is built without them.
if(NOT GANNET_SANITIZE AND GANNET_BUILD_PYTHON)
  add_test(NAME Install.PackageAndOutOfTreeTarget
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(Install.PackageAndOutOfTreeTarget PROPERTIES LABELS install TIMEOUT 600)
endif()
