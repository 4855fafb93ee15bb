# Every *.cpp here joins one test binary; the in-code test models of
# tests/core are compiled in too. The stiffrt-sim tests run the real binary.
file(GLOB SIM_BUS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_sim_bus ${SIM_BUS_TEST_SOURCES} ${PROJECT_SOURCE_DIR}/tests/core/test_models.cpp)
target_link_libraries(test_sim_bus PRIVATE stiffrt::sim_bus stiffrt_test_support GTest::gtest_main)
target_include_directories(test_sim_bus PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/core)
add_dependencies(test_sim_bus stiffrt-sim)
target_compile_definitions(test_sim_bus PRIVATE STIFFRT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
                           STIFFRT_SIM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                           STIFFRT_SIM_TOOL="$<TARGET_FILE:stiffrt-sim>")
gtest_discover_tests(test_sim_bus DISCOVERY_TIMEOUT 60)
