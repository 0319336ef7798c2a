# The Python module `riskplan` (python/): pybind11 over api/ and the batched descent models.
# Debian's interpreter is used (/usr/bin/python3: the one python3-numpy, python3-pytest and
# pybind11-dev are built for), not whatever `python3` comes first on PATH (e.g. a pyenv shim);
# -DPython3_EXECUTABLE=... chooses another. RISKPLAN_BUILD_PYTHON is ON when pybind11 and the
# interpreter's development files are found, so a machine without them still builds the rest.

set(RISKPLAN_PYTHON_FOUND OFF)
if(NOT RISKPLAN_SANITIZE)  # an ASan extension would need libasan preloaded into python3
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
        "Python interpreter of the riskplan module (Debian's, which python3-numpy serves)")
  endif()
  find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 QUIET CONFIG)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(RISKPLAN_PYTHON_FOUND ON)
  endif()
endif()

option(RISKPLAN_BUILD_PYTHON "Build the Python module riskplan (pybind11-dev, python3-dev)"
       ${RISKPLAN_PYTHON_FOUND})
if(RISKPLAN_BUILD_PYTHON AND NOT RISKPLAN_PYTHON_FOUND)
  if(RISKPLAN_SANITIZE)
    message(FATAL_ERROR "RISKPLAN_BUILD_PYTHON does not go with RISKPLAN_SANITIZE")
  endif()
  riskplan_require(RISKPLAN_PYTHON_FOUND "pybind11 and the Python 3 headers" "pybind11-dev python3-dev")
endif()
if(RISKPLAN_BUILD_PYTHON)
  message(STATUS "riskplan: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION})")
  # Where `cmake --install` puts the module: below the prefix, where Debian's python3 looks for
  # /usr/local (sys.path holds /usr/local/lib/python3.X/dist-packages).
  set(RISKPLAN_PYTHON_INSTALL_DIR
      "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
      CACHE STRING "Install folder of the Python module riskplan (relative: below the prefix)")
endif()
