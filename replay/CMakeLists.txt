# stiffrt::replay — `stiffrt replay`: a recorded CAN session fed back through
# the runtime. The log reader and tick splitter (replay_log), the two verdicts
# (replay_check) and the replay run (replay_run). On top of the layering: it
# uses the runtime's public interface only (stiffrt/firmware_rt/...), never its
# private headers; the `stiffrt` executable links it for the subcommand.
find_package(yaml-cpp REQUIRED)

file(GLOB STIFFRT_REPLAY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(stiffrt_replay ${STIFFRT_REPLAY_SOURCES})
add_library(stiffrt::replay ALIAS stiffrt_replay)
target_include_directories(stiffrt_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stiffrt_replay PUBLIC stiffrt::firmware_rt_lib stiffrt::drivers
                      PRIVATE stiffrt::common yaml-cpp)
