# The Python module gannet (README, "Python"): python/gannet/ (the package) around gannet._core
# (pybind11, module.cpp), laid out in build/python/gannet/ so that PYTHONPATH=build/python imports
# it, and installed into PREFIX/lib/python3.X/dist-packages/gannet. Debian's python3 builds and
# tests it (python3-dev, pybind11-dev, python3-numpy, python3-pytest): the python3 first on PATH
# may be another one, without them.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
gannet_require(Python3_FOUND "Python 3 with its headers and NumPy" "python3-dev python3-numpy")
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
gannet_require(pybind11_FOUND "pybind11 2.10" pybind11-dev)

set(GANNET_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
pybind11_add_module(gannet_python NO_EXTRAS module.cpp python_target.cpp)
target_link_libraries(gannet_python PRIVATE gannet_cases gannet_warnings)
set_target_properties(gannet_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${GANNET_PYTHON_DIR}/gannet)
# pybind11's own headers are not gannet's to fix.
target_compile_options(gannet_python PRIVATE -Wno-shadow -Wno-conversion -Wno-old-style-cast)

add_custom_command(OUTPUT ${GANNET_PYTHON_DIR}/gannet/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/gannet/__init__.py
    ${GANNET_PYTHON_DIR}/gannet/__init__.py
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gannet/__init__.py VERBATIM)
add_custom_target(gannet_python_package ALL DEPENDS ${GANNET_PYTHON_DIR}/gannet/__init__.py)
add_dependencies(gannet_python gannet_python_package)

set(GANNET_PYTHON_INSTALL_DIR
  ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
  CACHE STRING "Where cmake --install puts the Python package gannet, under the prefix")
install(TARGETS gannet_python LIBRARY DESTINATION ${GANNET_PYTHON_INSTALL_DIR}/gannet)
install(FILES gannet/__init__.py DESTINATION ${GANNET_PYTHON_INSTALL_DIR}/gannet)

if(GANNET_BUILD_TESTS)
  # pytest over python/tests/ and examples/python/, with the module of this build.
  add_test(NAME Python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
      ${PROJECT_SOURCE_DIR}/examples/python
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(Python.pytest PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${GANNET_PYTHON_DIR};GANNET_SOURCE_DIR=${PROJECT_SOURCE_DIR};GANNET_BINARY=$<TARGET_FILE:gannet>")
endif()
