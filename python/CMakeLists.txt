# The Python module trigrasp (docs/python.md): pybind11 bindings over the
# libraries, built as build/python/trigrasp.<abi>.so beside its stub
# trigrasp.pyi, so that `PYTHONPATH=build/python python3 -c "import trigrasp"`
# works from the build tree. pip builds this target too (setup.py).
pybind11_add_module(trigrasp_python MODULE NO_EXTRAS
  src/module.cpp
  src/bind_object.cpp
  src/bind_plan.cpp
  src/bind_physics.cpp
  src/bind_experiment.cpp
)
set_target_properties(trigrasp_python PROPERTIES OUTPUT_NAME trigrasp LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(trigrasp_python PRIVATE trigrasp::planner trigrasp::planner_report trigrasp::silhouette
                                               trigrasp::sim_engines trigrasp::sim_report trigrasp::experiment
                                               trigrasp_options)
target_compile_definitions(trigrasp_python PRIVATE TRIGRASP_VERSION="${PROJECT_VERSION}")
# The libraries' symbols stay inside the module.
target_link_options(trigrasp_python PRIVATE -Wl,--exclude-libs,ALL)
configure_file(trigrasp.pyi ${CMAKE_CURRENT_BINARY_DIR}/trigrasp.pyi COPYONLY)

# cmake --install: the module and its stub into the interpreter's
# site-packages (TRIGRASP_PYTHON_INSTALL_DIR to choose another folder).
set(TRIGRASP_PYTHON_INSTALL_DIR "${Python3_SITEARCH}" CACHE PATH "Folder cmake --install puts the Python module in")
install(TARGETS trigrasp_python LIBRARY DESTINATION ${TRIGRASP_PYTHON_INSTALL_DIR} COMPONENT python)
install(FILES trigrasp.pyi DESTINATION ${TRIGRASP_PYTHON_INSTALL_DIR} COMPONENT python)

if(NOT TRIGRASP_BUILD_TESTS)
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE trigrasp_pytest_missing
                OUTPUT_QUIET ERROR_QUIET)
if(trigrasp_pytest_missing)
  message(STATUS "trigrasp: ${Python3_EXECUTABLE} lacks pytest or numpy; the Python tests are not added")
  return()
endif()
# Under a sanitizer the module needs its runtime loaded first: the
# interpreter is not instrumented (docs/python.md, docs/testing.md).
set(trigrasp_python_env
  PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}
  PYTHONDONTWRITEBYTECODE=1
  TRIGRASP_CLI=$<TARGET_FILE:trigrasp>
  TRIGRASP_BUILD_DIR=${PROJECT_BINARY_DIR}
)
if(trigrasp_sanitize STREQUAL "address")
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(trigrasp_asan_runtime libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so)
  else()
    set(trigrasp_asan_runtime libasan.so)
  endif()
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${trigrasp_asan_runtime}
                  OUTPUT_VARIABLE trigrasp_asan_path OUTPUT_STRIP_TRAILING_WHITESPACE)
  # The interpreter's own allocations are not freed at exit: no leak check.
  list(APPEND trigrasp_python_env LD_PRELOAD=${trigrasp_asan_path}
       ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 TRIGRASP_SANITIZED=1)
endif()
# One ctest test per file of the suite, label python.
foreach(t api cli_equality concurrency hostile_input examples install)
  add_test(NAME python_${t}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${t}.py)
  set_tests_properties(python_${t} PROPERTIES LABELS python ENVIRONMENT "${trigrasp_python_env}")
endforeach()
