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

# scripts/paper-figures with the built binaries into a scratch directory:
# every SVG it writes (the paper's Fig. 2-11) must be well-formed.
if(TARGET stiffrt)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME PaperFiguresScript.WritesWellFormedSvg
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_paper_figures.py ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:stiffrt-analyze> $<TARGET_FILE:stiffrt> ${CMAKE_CURRENT_BINARY_DIR}/paper_figures)
  set_tests_properties(PaperFiguresScript.WritesWellFormedSvg PROPERTIES TIMEOUT 900)
endif()

# Every executable and subcommand answers --help with exit 0; its help and
# its man page name every flag and exit code of its code.
if(TARGET stiffrt AND TARGET stiffrt-can AND TARGET stiffrt-sim)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME HelpAndMan.EveryFlagAndExitCodeInBoth
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_help_and_man.py ${PROJECT_SOURCE_DIR}
                   stiffrt=$<TARGET_FILE:stiffrt> stiffrt-analyze=$<TARGET_FILE:stiffrt-analyze>
                   stiffrt-can=$<TARGET_FILE:stiffrt-can> stiffrt-sim=$<TARGET_FILE:stiffrt-sim>)
endif()
