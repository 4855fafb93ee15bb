# stiffrt::core — robot model, kinematics, dynamics, stiffness feasibility and
# the controller law. Depends on Eigen only; loaders add yaml-cpp and urdfdom.
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)

# src/feasibility/ and src/maps/: the first rooms of the per-concern layout
# (issue 20); listed until the layout's own globs land.
file(GLOB STIFFRT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/feasibility/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/maps/*.cpp)
# The start-up error base, header-only, shared by core and drivers (error/).
add_library(stiffrt_error INTERFACE)
add_library(stiffrt::error ALIAS stiffrt_error)
target_include_directories(stiffrt_error INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/error/include)

add_library(stiffrt_core ${STIFFRT_CORE_SOURCES})
add_library(stiffrt::core ALIAS stiffrt_core)
target_include_directories(stiffrt_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stiffrt_core PUBLIC Eigen3::Eigen stiffrt::error PRIVATE stiffrt::common yaml-cpp tinyxml2 ${urdfdom_LIBRARIES})  # tinyxml2: URDF pre-pass (libtinyxml2-dev)
target_include_directories(stiffrt_core SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
set_target_properties(stiffrt_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()
