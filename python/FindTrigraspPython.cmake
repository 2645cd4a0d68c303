# Finds the interpreter the Python module is built for and pybind11, and sets
# TRIGRASP_PYTHON_FOUND (the default of the TRIGRASP_PYTHON option).
#
# The interpreter is Python3_EXECUTABLE when given (-DPython3_EXECUTABLE=...;
# pip passes its own). Otherwise the system's /usr/bin/python3 is preferred
# when it imports numpy: Debian's python3-numpy, python3-pytest and
# python3-matplotlib are installed for it, and a pyenv or conda python3 found
# earlier on PATH usually lacks them. Failing that, FindPython3 chooses.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  execute_process(COMMAND /usr/bin/python3 -c "import numpy" RESULT_VARIABLE trigrasp_system_numpy
                  OUTPUT_QUIET ERROR_QUIET)
  if(trigrasp_system_numpy EQUAL 0)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the trigrasp module")
  endif()
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module QUIET)
set(TRIGRASP_PYTHON_FOUND OFF)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(TRIGRASP_PYTHON_FOUND ON)
  endif()
endif()
