# Every *.cpp here joins one test binary.
file(GLOB FIRMWARE_RT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_firmware_rt ${FIRMWARE_RT_TEST_SOURCES})
target_link_libraries(test_firmware_rt PRIVATE stiffrt::firmware_rt_lib stiffrt_test_support GTest::gtest_main)
target_compile_definitions(test_firmware_rt PRIVATE STIFFRT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                           STIFFRT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
gtest_discover_tests(test_firmware_rt DISCOVERY_TIMEOUT 60)
