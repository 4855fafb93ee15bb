# Fuzz targets for the parsers that read outside input: the candump reader,
# the MIT decoder (and the joint map behind it), the cannelloni decoder, the
# config readers (runtime, joint map, simulator, model YAML) and the LCM
# command decoder.
#
#   clang:  cmake -B build/fuzz -DSTIFFRT_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++
#           -> real libFuzzer binaries (ASan + UBSan), each also run briefly by ctest
#   other:  the same sources with replay_main.cpp: the seed corpus plus a few
#           thousand deterministic pseudo-random and mutated inputs, as a
#           ctest smoke run of about a second.
option(STIFFRT_FUZZ "Build libFuzzer fuzz targets (needs clang)" OFF)
find_package(yaml-cpp REQUIRED)

set(STIFFRT_FUZZ_TARGETS candump mit cannelloni)
set(libfuzzer OFF)
if(STIFFRT_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(libfuzzer ON)
  else()
    message(WARNING "STIFFRT_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++); building replay drivers instead")
  endif()
endif()

if(libfuzzer)
  # The driver sources built once more with coverage instrumentation, which
  # libFuzzer needs to steer; sanitizers catch what a plain crash would not.
  file(GLOB_RECURSE fuzz_driver_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/drivers/src/*.cpp)
  add_library(stiffrt_drivers_fuzz STATIC ${fuzz_driver_sources})
  target_include_directories(stiffrt_drivers_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/drivers/include)
  target_link_libraries(stiffrt_drivers_fuzz PUBLIC stiffrt::error stiffrt::common yaml-cpp)
  target_compile_options(stiffrt_drivers_fuzz PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
endif()

foreach(name ${STIFFRT_FUZZ_TARGETS})
  set(target fuzz_${name})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(libfuzzer)
    add_executable(${target} ${target}.cpp)
    target_link_libraries(${target} PRIVATE stiffrt_drivers_fuzz)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/work_${name})
    file(MAKE_DIRECTORY ${work})
    set(test_name ${target}_libfuzzer)
    add_test(NAME ${test_name} COMMAND ${target} -runs=20000 -seed=1 ${work} ${corpus})
  else()
    add_executable(${target} ${target}.cpp replay_main.cpp)
    target_link_libraries(${target} PRIVATE stiffrt::drivers)
    set(test_name ${target}_smoke)
    add_test(NAME ${test_name} COMMAND ${target} ${corpus})
  endif()
  set_tests_properties(${test_name} PROPERTIES TIMEOUT 60 LABELS fuzz)
endforeach()

# The readers behind firmware_rt: every config reader (through the shared
# strict YAML loader) and the LCM command decoder. They link the whole
# runtime library; under libFuzzer only the target file is instrumented for
# coverage (the libraries still run under ASan/UBSan through the target).
foreach(name config command)
  set(target fuzz_${name})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(libfuzzer)
    add_executable(${target} ${target}.cpp)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    set(test_name ${target}_libfuzzer)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/work_${name})
    file(MAKE_DIRECTORY ${work})
    add_test(NAME ${test_name} COMMAND ${target} -runs=20000 -seed=1 ${work} ${corpus})
  else()
    add_executable(${target} ${target}.cpp replay_main.cpp)
    set(test_name ${target}_smoke)
    add_test(NAME ${test_name} COMMAND ${target} ${corpus})
  endif()
  target_link_libraries(${target} PRIVATE stiffrt::firmware_rt_lib stiffrt::sim_bus)
  set_tests_properties(${test_name} PROPERTIES TIMEOUT 120 LABELS fuzz)
endforeach()
