# stiffrt-analyze: the offline analysis CLI. Each subcommand is one
# cmd_<name>.cpp here, compiled into the executable so that its static
# registration runs. Below it two small libraries:
#  - stiffrt_cli: flag parsing, JSON conversion, the subcommand registry;
#  - stiffrt_analysis: the analysis behind model/region/optimize --json
#    (analysis_report.hpp) and its input checks (analysis_setup.hpp), shared
#    with the Python module (python/) so that the two give the same answers.
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(stiffrt_cli STATIC cli.cpp)
target_include_directories(stiffrt_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stiffrt_cli PUBLIC stiffrt::common stiffrt::core nlohmann_json::nlohmann_json)
set_target_properties(stiffrt_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(stiffrt_analysis STATIC analysis/analysis_report.cpp analysis/analysis_setup.cpp
            analysis/runtime_config_inputs.cpp analysis/map_box.cpp analysis/map_csv.cpp)
target_link_libraries(stiffrt_analysis PUBLIC stiffrt_cli PRIVATE stiffrt::common yaml-cpp)
set_target_properties(stiffrt_analysis PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB STIFFRT_ANALYZE_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# Helpers of the figures: plane sections of the regions, SVG output.
file(GLOB STIFFRT_ANALYZE_HELPERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/figures/*.cpp)
add_executable(stiffrt-analyze analyze_main.cpp ${STIFFRT_ANALYZE_COMMANDS} ${STIFFRT_ANALYZE_HELPERS}
               analysis/trajectory_csv_reader.cpp map_progress.cpp)
target_link_libraries(stiffrt-analyze PRIVATE stiffrt_analysis)
