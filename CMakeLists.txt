cmake_minimum_required(VERSION 3.22)
project(stiffrt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STIFFRT_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(STIFFRT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(STIFFRT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
set(STIFFRT_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

add_compile_options(-Wall -Wextra -Wpedantic)
if(STIFFRT_WERROR)
  add_compile_options(-Werror)
endif()
# Checks to leave out of STIFFRT_SANITIZE (after it on the command line, so
# that they stay out), e.g. "alignment,vptr": the dev preset drops those two
# UBSan checks, which nearly double its compile time on Eigen code (x86-64
# tolerates misaligned scalars, Eigen checks its own vector alignment).
set(STIFFRT_NO_SANITIZE "" CACHE STRING "Sanitizer checks to leave out, e.g. alignment,vptr")
if(STIFFRT_SANITIZE)
  add_compile_options(-fsanitize=${STIFFRT_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${STIFFRT_SANITIZE})
  if(STIFFRT_NO_SANITIZE)
    add_compile_options(-fno-sanitize=${STIFFRT_NO_SANITIZE})
    add_link_options(-fno-sanitize=${STIFFRT_NO_SANITIZE})
  endif()
endif()

# Python bindings (python/): on by default when pybind11 (Debian pybind11-dev)
# is installed. Debian's interpreter, so that its numpy is the one imported.
if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the stiffrt module and its tests")
endif()
# Off under sanitizers: an instrumented module cannot load into a plain interpreter.
find_package(pybind11 2.6 CONFIG QUIET)
set(STIFFRT_PYTHON_DEFAULT ${pybind11_FOUND})
if(STIFFRT_SANITIZE)
  set(STIFFRT_PYTHON_DEFAULT OFF)
endif()
option(STIFFRT_BUILD_PYTHON "Build the Python module stiffrt (python/, needs pybind11)" ${STIFFRT_PYTHON_DEFAULT})

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# One target per folder. A folder joins the build once it has a CMakeLists.txt,
# so areas can land one at a time.
foreach(area common core drivers sim_bus firmware_rt replay)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

if(STIFFRT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(STIFFRT_BUILD_PYTHON AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "STIFFRT_BUILD_PYTHON is ON but pybind11 was not found (apt-get install pybind11-dev)")
  endif()
  add_subdirectory(python)
endif()

# Install rules, the CMake and pkg-config package, the Debian package (cpack).
include(stiffrt_install)
include(stiffrt_package)
if(STIFFRT_BUILD_TESTS)
  add_subdirectory(tests/package)
endif()
