# The Python module: pybind11 bindings of the public API, built for the system's
# python3 (Debian's numpy), and a package directory that `import isocast` finds with
# PYTHONPATH=<build>/python.
#
# Defaults to /usr/bin/python3: a pyenv or venv python that comes first on PATH usually has
# another numpy (or none), and a module built for one interpreter does not load in another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the isocast module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(_isocast_python_default ON)
else()
  set(_isocast_python_default OFF)
endif()
option(ISOCAST_BUILD_PYTHON "Build the Python module (needs pybind11 and numpy)"
  ${_isocast_python_default})
if(NOT ISOCAST_BUILD_PYTHON)
  if(_isocast_python_default)
    message(STATUS "isocast: Python module skipped (ISOCAST_BUILD_PYTHON=OFF)")
  else()
    message(STATUS "isocast: Python module skipped: it needs ${Python3_EXECUTABLE} with its "
                   "headers and numpy, and pybind11 (Debian: pybind11-dev python3-numpy)")
  endif()
  return()
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "ISOCAST_BUILD_PYTHON needs Python3 (Interpreter, Development.Module, "
                      "NumPy) and pybind11 (Debian: pybind11-dev python3-numpy)")
endif()
message(STATUS "isocast: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}, "
               "numpy ${Python3_NumPy_VERSION}, pybind11 ${pybind11_VERSION})")

# The package: isocast/__init__.py (pure Python: the convenience render) around the extension
# isocast/_isocast*.so.
set(ISOCAST_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set(ISOCAST_PYTHON_PACKAGE_DIR ${ISOCAST_PYTHON_DIR}/isocast)

file(GLOB ISOCAST_PYTHON_SOURCES CONFIGURE_DEPENDS *.cpp)
# NO_EXTRAS: no LTO or stripping; the module links the static library as it was built.
pybind11_add_module(isocast_python MODULE NO_EXTRAS ${ISOCAST_PYTHON_SOURCES})
set_target_properties(isocast_python PROPERTIES
  OUTPUT_NAME _isocast
  LIBRARY_OUTPUT_DIRECTORY ${ISOCAST_PYTHON_PACKAGE_DIR})
target_compile_options(isocast_python PRIVATE ${ISOCAST_WARNINGS})
target_compile_definitions(isocast_python PRIVATE ISOCAST_VERSION="${PROJECT_VERSION}")
target_link_libraries(isocast_python PRIVATE isocast Python3::NumPy)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  # Keep the static library's symbols (and libpng's, zlib's) out of the module's dynamic table.
  target_link_options(isocast_python PRIVATE -Wl,--exclude-libs,ALL)
endif()

add_custom_command(TARGET isocast_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/isocast/__init__.py
    ${ISOCAST_PYTHON_PACKAGE_DIR}/__init__.py
  COMMENT "Copying the isocast Python package" VERBATIM)
# Re-copy when only __init__.py changed.
set_property(TARGET isocast_python APPEND PROPERTY LINK_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/isocast/__init__.py)

# `cmake --install` puts the package into this folder when it is set (a site-packages folder,
# absolute or relative to the prefix). Without it, only `cmake --install --component python
# --prefix SITE` does, into SITE/isocast: setup.py installs the module into its wheel that way.
set(ISOCAST_PYTHON_INSTALL_DIR "" CACHE PATH
  "site-packages folder that cmake --install puts the isocast package into (empty: none)")
if(ISOCAST_PYTHON_INSTALL_DIR)
  set(_isocast_python_install DESTINATION ${ISOCAST_PYTHON_INSTALL_DIR}/isocast COMPONENT python)
else()
  set(_isocast_python_install DESTINATION isocast COMPONENT python EXCLUDE_FROM_ALL)
endif()
install(TARGETS isocast_python LIBRARY ${_isocast_python_install})
install(FILES isocast/__init__.py ${_isocast_python_install})

if(ISOCAST_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE _isocast_pytest
    OUTPUT_QUIET ERROR_QUIET)
  if(NOT _isocast_pytest EQUAL 0)
    message(STATUS "isocast: no pytest for ${Python3_EXECUTABLE}: the Python tests are left out "
                   "(Debian: python3-pytest)")
  endif()
endif()
if(ISOCAST_BUILD_TESTS AND _isocast_pytest EQUAL 0)
  # pytest through the built package, from the source tree (no cache or bytecode written there).
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${ISOCAST_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;ISOCAST_CLI=$<TARGET_FILE:isocast_cli>;ISOCAST_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

if(ISOCAST_BUILD_TESTS)
  # pip install of the source tree into a fresh venv, then a render through the installed
  # package. setup.py builds and installs the module from this build tree
  # (ISOCAST_CMAKE_BUILD_DIR), so the library is compiled once, not again for pip.
  add_test(NAME python.venv_install
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/venv_install.py
      ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/venv_install ${PROJECT_VERSION}
      ${PROJECT_BINARY_DIR})
  set_tests_properties(python.venv_install PROPERTIES TIMEOUT 600)
endif()
