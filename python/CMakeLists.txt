# The Python package `stiffrt` (pybind11): the analysis of stiffrt-analyze,
# pycapacity-compatible capacity functions and the capability maps. The
# package is python/stiffrt/*.py (the pandas/Dask side of the maps) and the
# extension stiffrt._stiffrt (everything in C++), which __init__.py
# re-exports. Built into build/<preset>/python/stiffrt/ so that
# `PYTHONPATH=build/<preset>/python /usr/bin/python3 -c "import stiffrt"` works.
if(NOT TARGET stiffrt_analysis)
  message(STATUS "stiffrt: Python module skipped (needs core/apps)")
  return()
endif()

pybind11_add_module(stiffrt_python MODULE src/bindings/module.cpp src/bindings/analysis_bindings.cpp
                    src/bindings/polytope_class.cpp src/bindings/capacity_bindings.cpp src/bindings/py_convert.cpp
                    src/bindings/model_pickle.cpp src/bindings/capability_map_bindings.cpp
                    src/capacity.cpp src/capacity_detail.cpp src/force_capacity.cpp src/polytope_ops.cpp)
set(STIFFRT_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/stiffrt)
set_target_properties(stiffrt_python PROPERTIES OUTPUT_NAME _stiffrt LIBRARY_OUTPUT_DIRECTORY ${STIFFRT_PYTHON_PACKAGE_DIR})
target_include_directories(stiffrt_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(stiffrt_python PRIVATE stiffrt_analysis stiffrt::common stiffrt::core)

# The package's Python files, copied next to the extension at build time (a
# changed file is copied again by the next build of stiffrt_python).
file(GLOB STIFFRT_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stiffrt/*.py)
set(_stiffrt_py_copies "")
foreach(py_file ${STIFFRT_PYTHON_FILES})
  get_filename_component(py_name ${py_file} NAME)
  add_custom_command(OUTPUT ${STIFFRT_PYTHON_PACKAGE_DIR}/${py_name}
                     COMMAND ${CMAKE_COMMAND} -E copy ${py_file} ${STIFFRT_PYTHON_PACKAGE_DIR}/${py_name}
                     DEPENDS ${py_file} VERBATIM)
  list(APPEND _stiffrt_py_copies ${STIFFRT_PYTHON_PACKAGE_DIR}/${py_name})
endforeach()
add_custom_target(stiffrt_python_files DEPENDS ${_stiffrt_py_copies})
add_dependencies(stiffrt_python stiffrt_python_files)
# An older build tree held the extension as python/stiffrt.<abi>.so, which
# would shadow the package: remove it.
file(GLOB _stiffrt_old_extension ${CMAKE_CURRENT_BINARY_DIR}/stiffrt.*.so)
if(_stiffrt_old_extension)
  file(REMOVE ${_stiffrt_old_extension})
endif()

# Debian's path for architecture-dependent modules (with the /usr prefix of a
# package: /usr/lib/python3/dist-packages).
set(STIFFRT_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING "Where `make install` puts the stiffrt package")
install(TARGETS stiffrt_python LIBRARY DESTINATION ${STIFFRT_PYTHON_INSTALL_DIR}/stiffrt)
install(FILES ${STIFFRT_PYTHON_FILES} DESTINATION ${STIFFRT_PYTHON_INSTALL_DIR}/stiffrt)

# pytest suites, one ctest entry a file. STIFFRT_PYCAPACITY_SRC: a copy of
# pycapacity's source (a directory holding the `pycapacity` package, or a git
# directory of github.com/auctus-team/pycapacity) for the tests that compare
# with it; they skip, saying so, without it (pycapacity is not in Debian).
set(STIFFRT_PYCAPACITY_SRC "$ENV{PYCAPACITY_SRC}" CACHE PATH "pycapacity source for the comparison tests (optional)")
if(STIFFRT_BUILD_TESTS AND TARGET stiffrt-analyze)
  execute_process(COMMAND ${PYTHON_EXECUTABLE} -c "import pytest, numpy, yaml" RESULT_VARIABLE STIFFRT_PYTEST_MISSING
                  OUTPUT_QUIET ERROR_QUIET)
  if(STIFFRT_PYTEST_MISSING)
    message(STATUS "stiffrt: Python tests skipped (${PYTHON_EXECUTABLE} lacks pytest, numpy or yaml)")
  else()
    file(GLOB STIFFRT_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
    foreach(test_file ${STIFFRT_PYTHON_TESTS})
      get_filename_component(test_name ${test_file} NAME_WE)
      add_test(NAME python_${test_name}
               COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
      set_tests_properties(python_${test_name} PROPERTIES ENVIRONMENT
        "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};STIFFRT_ANALYZE=$<TARGET_FILE:stiffrt-analyze>;STIFFRT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYCAPACITY_SRC=${STIFFRT_PYCAPACITY_SRC}"
        TIMEOUT 300)
    endforeach()
  endif()
endif()
