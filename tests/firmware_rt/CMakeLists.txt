# Every *.cpp here joins one test binary.
file(GLOB FIRMWARE_RT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
find_package(nlohmann_json 3 REQUIRED)
add_executable(test_firmware_rt ${FIRMWARE_RT_TEST_SOURCES})
target_link_libraries(test_firmware_rt PRIVATE stiffrt::firmware_rt_lib stiffrt::sim_link stiffrt_test_support GTest::gtest_main
                      nlohmann_json::nlohmann_json)
# The process tests run the real executable.
add_dependencies(test_firmware_rt stiffrt)
target_compile_definitions(test_firmware_rt PRIVATE STIFFRT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                           STIFFRT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
                           STIFFRT_TOOL="$<TARGET_FILE:stiffrt>"
                           STIFFRT_BIN="$<TARGET_FILE:stiffrt>"
                           STIFFRT_NETNS_RUN="${PROJECT_SOURCE_DIR}/scripts/netns-run")
gtest_discover_tests(test_firmware_rt DISCOVERY_TIMEOUT 60)
