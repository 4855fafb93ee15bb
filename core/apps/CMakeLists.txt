# stiffrt-analyze: the offline analysis CLI. Each subcommand is one
# cmd_<name>.cpp here, compiled into the executable so that its static
# registration runs; the shared helpers (cli.hpp) are a small library.
find_package(nlohmann_json 3 REQUIRED)

add_library(stiffrt_cli STATIC cli.cpp)
target_include_directories(stiffrt_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stiffrt_cli PUBLIC stiffrt::common stiffrt::core nlohmann_json::nlohmann_json)

file(GLOB STIFFRT_ANALYZE_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# Helpers of the analysis subcommands (region, optimize, sweep): analysis
# config and inputs, plane sections of the regions, SVG figures.
file(GLOB STIFFRT_ANALYZE_HELPERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/svg_*.cpp)
add_executable(stiffrt-analyze analyze_main.cpp ${STIFFRT_ANALYZE_COMMANDS} ${STIFFRT_ANALYZE_HELPERS}
               analysis_setup.cpp region_section.cpp)
find_package(yaml-cpp REQUIRED)
target_link_libraries(stiffrt-analyze PRIVATE stiffrt_cli stiffrt::common yaml-cpp)
