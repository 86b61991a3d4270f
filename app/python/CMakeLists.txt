# The Python module impedance_lab: a package folder holding the compiled extension _impedance_lab
# and the pure-Python parts (dask.py). Built only when Python 3's development files, NumPy and
# pybind11 are found; importable from the build tree with PYTHONPATH=<build>/app/python.

# Debian's interpreter by default: it is the one with Debian's numpy, distributed, matplotlib and
# pytest (a pyenv or venv python3 earlier on PATH would build an extension they cannot import).
# -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 for the module and its tests")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module impedance_lab: not built (needs python3-dev, python3-numpy and "
                 "pybind11-dev; -DIMPLAB_BUILD_PYTHON=OFF silences this)")
  return()
endif()
message(STATUS "Python module impedance_lab: for ${Python3_EXECUTABLE} (${Python3_VERSION})")

set(IMPLAB_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/impedance_lab)

# NO_EXTRAS: link-time optimisation follows the project's IMPLAB_LTO like every other target.
pybind11_add_module(_impedance_lab NO_EXTRAS
  module.cpp
  py_json.cpp
  run_binding.cpp
  scenario_binding.cpp
  sweep_binding.cpp)
target_link_libraries(_impedance_lab PRIVATE implab_core implab_warnings)
implab_unity_build(_impedance_lab)
target_compile_definitions(_impedance_lab PRIVATE IMPLAB_VERSION="${PROJECT_VERSION}")
set_target_properties(_impedance_lab PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${IMPLAB_PYTHON_PACKAGE_DIR}
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map
  AUTOMOC OFF)  # no Qt here
# Only PyInit__impedance_lab is exported (exports.map says why: speed).
target_link_options(_impedance_lab PRIVATE
  "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map")

# The pure-Python files go beside the extension, so the build folder holds the whole package.
set(IMPLAB_PYTHON_SOURCES impedance_lab/__init__.py impedance_lab/dask.py)
foreach(file IN LISTS IMPLAB_PYTHON_SOURCES)
  configure_file(${file} ${CMAKE_CURRENT_BINARY_DIR}/${file} COPYONLY)
endforeach()

# Installed where Debian's python3 looks: <prefix>/lib/python3/dist-packages (prefix /usr for the
# .deb; with /usr/local, set IMPLAB_PYTHON_INSTALL_DIR to lib/python3.11/dist-packages or use
# PYTHONPATH).
set(IMPLAB_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where the package impedance_lab is installed, relative to the prefix")
install(TARGETS _impedance_lab LIBRARY DESTINATION ${IMPLAB_PYTHON_INSTALL_DIR}/impedance_lab)
install(FILES ${IMPLAB_PYTHON_SOURCES} DESTINATION ${IMPLAB_PYTHON_INSTALL_DIR}/impedance_lab)

# For the tests (tests/python) and the example: where the package is, and which interpreter.
set(IMPLAB_PYTHONPATH ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "")
set(IMPLAB_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "")
