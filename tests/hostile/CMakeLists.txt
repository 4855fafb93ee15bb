# tests/hostile: the table of hostile and careless inputs (configs, flags,
# files, logs, LCM commands, UDP datagrams, drive replies), each with the
# exit code, error text, event or counter it must produce. Process cases run
# the real executables under `timeout`, so a hang is a failure, never a wait.
find_package(nlohmann_json 3 REQUIRED)
add_executable(test_hostile hostile_process_test.cpp hostile_inprocess_test.cpp hostile_feedback_test.cpp
               common_mechanisms_test.cpp hostile_command_channel_test.cpp remote_commands_test.cpp
               command_channel_support.cpp hostile_inputs_round2_test.cpp hostile_output_test.cpp
               hostile_stop_test.cpp)
target_link_libraries(test_hostile PRIVATE stiffrt::firmware_rt_lib stiffrt::sim_link stiffrt_test_support GTest::gtest_main
                      nlohmann_json::nlohmann_json)
add_dependencies(test_hostile stiffrt stiffrt-can stiffrt-sim stiffrt-analyze)
target_compile_definitions(test_hostile PRIVATE STIFFRT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
                           STIFFRT_BIN="$<TARGET_FILE:stiffrt>"
                           STIFFRT_CAN_BIN="$<TARGET_FILE:stiffrt-can>"
                           STIFFRT_SIM_BIN="$<TARGET_FILE:stiffrt-sim>"
                           STIFFRT_E2E_CONFIG="${PROJECT_SOURCE_DIR}/tests/firmware_rt/data/lcm_e2e_4link.yaml"
                           STIFFRT_NETNS_RUN="${PROJECT_SOURCE_DIR}/scripts/netns-run"
                           STIFFRT_ANALYZE_BIN="$<TARGET_FILE:stiffrt-analyze>")
gtest_discover_tests(test_hostile DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS hostile)
