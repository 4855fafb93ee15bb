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

# ThreadSanitizer (scripts/test-tsan, the `tsan` preset): the suites that
# start threads, in a binary of their own, so that the TSan build compiles
# no other test. The Release and ASan builds run the same files inside
# test_firmware_rt.
if(STIFFRT_SANITIZE MATCHES "thread")
  add_executable(test_firmware_rt_threads tick/spsc_ring_test.cpp telemetry/telemetry_test.cpp
                 telemetry/command_receiver_test.cpp telemetry/command_wire_test.cpp
                 reporting/can_recorder_threads_test.cpp)
  target_include_directories(test_firmware_rt_threads PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_firmware_rt_threads PRIVATE stiffrt::firmware_rt_lib stiffrt::sim_link stiffrt_test_support
                        GTest::gtest_main nlohmann_json::nlohmann_json)
  add_dependencies(test_firmware_rt_threads stiffrt)
  target_compile_definitions(test_firmware_rt_threads PRIVATE STIFFRT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                             STIFFRT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config" STIFFRT_BIN="$<TARGET_FILE:stiffrt>")
  gtest_discover_tests(test_firmware_rt_threads DISCOVERY_TIMEOUT 120 PROPERTIES LABELS threads)
endif()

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
  # Its "Undecodable" column when a channel's viewer is opened by a double click
  # (issue 24 item 7): what the count is, measured in lcm-spy's own JVM.
  add_test(NAME LcmSpy.ViewerUndecodableIsTheOpeningRace
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns-run ${CMAKE_CURRENT_SOURCE_DIR}/telemetry/lcm_spy_viewers.sh
            ${PROJECT_SOURCE_DIR} $<TARGET_FILE:stiffrt> ${CMAKE_BINARY_DIR}/stiffrt_lcm.jar
            ${CMAKE_CURRENT_BINARY_DIR}/lcm_spy_viewers)
  set_tests_properties(LcmSpy.ViewerUndecodableIsTheOpeningRace PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS lcm)
endif()

# scripts/demo's pictures (scripts/demo-pictures) for every ready demo: the
# runtime config alone gives the analysis its model, Kc and push.
file(GLOB _demo_configs ${PROJECT_SOURCE_DIR}/config/demo_*.yaml)
foreach(_config ${_demo_configs})
  get_filename_component(_demo ${_config} NAME_WE)
  add_test(NAME DemoPictures.${_demo}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/demo_pictures.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:stiffrt>
                   $<TARGET_FILE:stiffrt-analyze> ${_config})
endforeach()
