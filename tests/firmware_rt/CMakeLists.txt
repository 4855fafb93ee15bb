# Every *.cpp here and in the folders below (one per firmware_rt concern, plus
# apps/ for the executable as a process) joins one test binary.
file(GLOB_RECURSE FIRMWARE_RT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
find_package(nlohmann_json 3 REQUIRED)
add_executable(test_firmware_rt ${FIRMWARE_RT_TEST_SOURCES})
target_include_directories(test_firmware_rt PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # lockstep_harness.hpp, bus_log.hpp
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

# lcm-spy in a real X window (Xvfb) while the runtime publishes, inside a
# private network namespace. Skips (77) without Xvfb/xwininfo/java or netns.
if(TARGET stiffrt_lcm_jar)
  file(GLOB _lcm_types ${PROJECT_SOURCE_DIR}/firmware_rt/lcmtypes/*.lcm)
  list(LENGTH _lcm_types _lcm_type_count)
  add_test(NAME LcmSpy.WindowDecodesARunningLoop
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns-run ${CMAKE_CURRENT_SOURCE_DIR}/telemetry/lcm_spy_window.sh
            ${PROJECT_SOURCE_DIR} $<TARGET_FILE:stiffrt> ${CMAKE_BINARY_DIR}/stiffrt_lcm.jar ${_lcm_type_count}
            ${CMAKE_CURRENT_BINARY_DIR}/lcm_spy_window)
  set_tests_properties(LcmSpy.WindowDecodesARunningLoop PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS lcm)
endif()
