# CLI tests: run the built stiffrt-analyze and check exit codes, messages and
# its JSON against closed forms.
if(NOT TARGET stiffrt-analyze)
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)
find_package(tinyxml2 REQUIRED)  # SVG well-formedness in the region/optimize tests
file(GLOB APPS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_apps ${APPS_TEST_SOURCES})
target_link_libraries(test_apps PRIVATE nlohmann_json::nlohmann_json tinyxml2::tinyxml2 Eigen3::Eigen GTest::gtest_main)
add_dependencies(test_apps stiffrt-analyze)
target_compile_definitions(test_apps PRIVATE STIFFRT_ANALYZE_EXE="$<TARGET_FILE:stiffrt-analyze>"
                           STIFFRT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
                           STIFFRT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/core/data")
gtest_discover_tests(test_apps DISCOVERY_TIMEOUT 60)
