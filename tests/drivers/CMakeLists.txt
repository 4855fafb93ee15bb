# Every *.cpp here joins one test binary. Live SocketCAN tests skip (with the
# reason) where the kernel has no AF_CAN; the log2asc test skips only when
# can-utils is absent.
file(GLOB_RECURSE DRIVERS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_drivers ${DRIVERS_TEST_SOURCES})
target_link_libraries(test_drivers PRIVATE stiffrt::drivers stiffrt_test_support GTest::gtest_main)
target_compile_definitions(test_drivers PRIVATE STIFFRT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(test_drivers DISCOVERY_TIMEOUT 60)
if(TARGET stiffrt-can)
  add_dependencies(test_drivers stiffrt-can)
  target_compile_definitions(test_drivers PRIVATE STIFFRT_CAN_TOOL="$<TARGET_FILE:stiffrt-can>")
endif()
