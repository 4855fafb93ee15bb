# Replay, golden logs, the two-process setup and can-utils interoperability.
# Tests that need can-utils skip (saying so) where it is absent.
set(STIFFRT_SHARED_TEST_DATA ${PROJECT_SOURCE_DIR}/tests/data)

add_executable(test_canutils_interop canutils_interop_test.cpp)
target_link_libraries(test_canutils_interop PRIVATE stiffrt::drivers GTest::gtest_main)
target_compile_definitions(test_canutils_interop PRIVATE
  STIFFRT_SHARED_TEST_DATA="${STIFFRT_SHARED_TEST_DATA}"
  STIFFRT_DRIVERS_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/drivers/data")
gtest_discover_tests(test_canutils_interop DISCOVERY_TIMEOUT 60)

add_test(NAME systemd_unit_verifies
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_systemd_unit.sh ${PROJECT_SOURCE_DIR}/scripts/systemd/stiffrt.service)
set_tests_properties(systemd_unit_verifies PROPERTIES SKIP_RETURN_CODE 77)

# --- Needs the runtime (stiffrt) and its library.
if(TARGET stiffrt)
  add_executable(test_replay replay_check_test.cpp replay_run_test.cpp replay_ticks_test.cpp replay_damiao_test.cpp)
  target_link_libraries(test_replay PRIVATE stiffrt::replay GTest::gtest_main)
  add_dependencies(test_replay stiffrt)
  target_compile_definitions(test_replay PRIVATE STIFFRT_SHARED_TEST_DATA="${STIFFRT_SHARED_TEST_DATA}"
                             STIFFRT_TOOL="$<TARGET_FILE:stiffrt>" STIFFRT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  gtest_discover_tests(test_replay DISCOVERY_TIMEOUT 60)

  find_package(nlohmann_json 3 REQUIRED)
  add_executable(test_two_process two_process_test.cpp)
  target_link_libraries(test_two_process PRIVATE stiffrt::replay stiffrt_test_support nlohmann_json::nlohmann_json GTest::gtest_main)
  add_dependencies(test_two_process stiffrt stiffrt-sim)
  target_compile_definitions(test_two_process PRIVATE STIFFRT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
                             STIFFRT_TOOL="$<TARGET_FILE:stiffrt>" STIFFRT_SIM_TOOL="$<TARGET_FILE:stiffrt-sim>")
  # Real time on a shared machine: one at a time, and not beside other heavy tests.
  gtest_discover_tests(test_two_process DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE TIMEOUT 120)

  # Golden sessions: each tests/data/golden/NAME.candump replays bit-exact
  # against NAME.yaml with the current build (scripts/regenerate-golden-logs).
  file(GLOB GOLDEN_LOGS CONFIGURE_DEPENDS ${STIFFRT_SHARED_TEST_DATA}/golden/*.candump)
  # The stop is not on the bus: the config's second line names the tick the
  # recorded run was told to stop (inference fails when a fault cuts the ramp).
  foreach(log ${GOLDEN_LOGS})
    get_filename_component(name ${log} NAME_WE)
    set(cfg ${STIFFRT_SHARED_TEST_DATA}/golden/${name}.yaml)
    file(STRINGS ${cfg} stop_line REGEX "^# golden-stop-tick: [0-9]+" LIMIT_COUNT 1)
    string(REGEX REPLACE "^# golden-stop-tick: ([0-9]+).*" "\\1" stop_tick "${stop_line}")
    add_test(NAME golden_replay_${name}
             COMMAND stiffrt replay --config ${cfg} --log ${log} --compare --stop-tick ${stop_tick})
  endforeach()
endif()
