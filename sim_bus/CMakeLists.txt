# stiffrt::sim_bus — a simulated robot on the CAN bus: rigid-body plant (core),
# drive emulation speaking the drivers' codecs, disturbances, seeded faults.
find_package(yaml-cpp REQUIRED)

file(GLOB STIFFRT_SIM_BUS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(stiffrt_sim_bus ${STIFFRT_SIM_BUS_SOURCES})
add_library(stiffrt::sim_bus ALIAS stiffrt_sim_bus)
target_include_directories(stiffrt_sim_bus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stiffrt_sim_bus PUBLIC stiffrt::core stiffrt::drivers Eigen3::Eigen PRIVATE stiffrt::common yaml-cpp)
set_target_properties(stiffrt_sim_bus PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(stiffrt-sim apps/stiffrt_sim.cpp)
target_link_libraries(stiffrt-sim PRIVATE stiffrt::common stiffrt::sim_bus)
