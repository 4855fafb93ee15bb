# Every *.cpp here joins one test binary, so suites can be added without
# touching this file. KDL (through kdl_parser) is the independent reference
# for kinematics and dynamics; it is never linked into stiffrt::core.
find_package(KDLReference REQUIRED)

file(GLOB_RECURSE CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_core ${CORE_TEST_SOURCES})
target_link_libraries(test_core PRIVATE stiffrt::core stiffrt::kdl_reference stiffrt_test_support GTest::gtest_main)
target_include_directories(test_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_core PRIVATE STIFFRT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
                           STIFFRT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60)
