find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test helpers: the heap-allocation counter used by every "the 1 kHz
# path does not allocate" test; running other programs; re-running a test in
# a private network namespace (scripts/netns-run) for LCM multicast.
add_library(stiffrt_test_support STATIC support/alloc_counter.cpp support/subprocess.cpp support/private_netns.cpp
            support/free_udp_port.cpp)
target_include_directories(stiffrt_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(stiffrt_test_support PUBLIC GTest::gtest)

add_executable(test_support support/alloc_counter_test.cpp support/private_netns_test.cpp)
target_link_libraries(test_support PRIVATE stiffrt_test_support GTest::gtest_main)
target_compile_definitions(test_support PRIVATE STIFFRT_NETNS_RUN="${PROJECT_SOURCE_DIR}/scripts/netns-run")
gtest_discover_tests(test_support)

# One folder of tests per area; each joins once it exists.
foreach(area core drivers sim_bus firmware_rt replay fuzz apps kernel hostile)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

if(STIFFRT_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# The layout rules of docs/architecture.md on the source tree: includes point
# down the layering, no stage includes another, every folder has its owner
# README and at most 12 sources.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layout.IncludesPointDownAndFoldersHaveOwners
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.py ${PROJECT_SOURCE_DIR})
