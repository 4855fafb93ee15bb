# stiffrt::drivers — CAN frames, buses (loopback, SocketCAN, UDP/cannelloni),
# candump logs, motor protocol codecs, the joint bus map. Depends on nothing of
# ours; yaml-cpp only for the joint-map config loader.
find_package(yaml-cpp REQUIRED)

# src/ by concern: buses/, logs/, protocols/<family>/, joint_map/.
file(GLOB_RECURSE STIFFRT_DRIVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(stiffrt_drivers ${STIFFRT_DRIVERS_SOURCES})
add_library(stiffrt::drivers ALIAS stiffrt_drivers)
target_include_directories(stiffrt_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stiffrt_drivers PUBLIC stiffrt::error PRIVATE stiffrt::common yaml-cpp)
set_target_properties(stiffrt_drivers PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()
