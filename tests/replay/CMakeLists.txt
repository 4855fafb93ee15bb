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
