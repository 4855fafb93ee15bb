# Every *.cpp here joins one test binary.
file(GLOB FIRMWARE_RT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_firmware_rt ${FIRMWARE_RT_TEST_SOURCES})
target_link_libraries(test_firmware_rt PRIVATE stiffrt::firmware_rt_lib stiffrt_test_support GTest::gtest_main)
target_compile_definitions(test_firmware_rt PRIVATE STIFFRT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                           STIFFRT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
                           STIFFRT_BIN="$<TARGET_FILE:stiffrt>"
                           STIFFRT_NETNS_RUN="${PROJECT_SOURCE_DIR}/scripts/netns-run")
# The process tests (bad configs and flags, LCM end to end) run the real binary.
add_dependencies(test_firmware_rt stiffrt)
gtest_discover_tests(test_firmware_rt DISCOVERY_TIMEOUT 60)
