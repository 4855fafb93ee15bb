# stiffrt::core — robot model, kinematics, dynamics, stiffness feasibility and
# the controller law. Depends on Eigen only; loaders add yaml-cpp and urdfdom.
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)

# src/ by the paper's layers: model/, feasibility/ (on model), control/ (on both).
file(GLOB_RECURSE STIFFRT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

add_library(stiffrt_core ${STIFFRT_CORE_SOURCES})
add_library(stiffrt::core ALIAS stiffrt_core)
target_include_directories(stiffrt_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)  # private headers by layer: "model/all_finite.hpp"
target_link_libraries(stiffrt_core PUBLIC Eigen3::Eigen stiffrt::error PRIVATE stiffrt::common yaml-cpp tinyxml2 ${urdfdom_LIBRARIES})  # tinyxml2: URDF pre-pass (libtinyxml2-dev)
target_include_directories(stiffrt_core SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
set_target_properties(stiffrt_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()
