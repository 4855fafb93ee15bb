# firmware_rt: the `stiffrt` runtime — its pieces (rings, timing, RT setup,
# safety state machine, config, LCM telemetry and commands) and the loop that
# composes them (Runtime) are a library so tests and replay can use them; the
# executable is apps/.
find_package(PkgConfig REQUIRED)
# Debian ships only lcm.pc (which pulls in glib); there is no CMake config.
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_package(yaml-cpp REQUIRED)
find_program(LCM_GEN lcm-gen REQUIRED)

# --- LCM types: C++ headers generated into the build tree (never committed).
file(GLOB STIFFRT_LCM_TYPES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lcmtypes/*.lcm)
set(LCM_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/lcmgen)
set(LCM_GEN_HEADERS "")
foreach(type_file ${STIFFRT_LCM_TYPES})
  get_filename_component(type_name ${type_file} NAME_WE)
  set(header ${LCM_GEN_DIR}/stiffrt_lcm/${type_name}.hpp)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${LCM_GEN_DIR}
    COMMAND ${LCM_GEN} -x --cpp-std c++11 --cpp-hpath ${LCM_GEN_DIR} ${type_file}
    DEPENDS ${type_file}
    COMMENT "lcm-gen (C++) ${type_name}.lcm"
    VERBATIM)
  list(APPEND LCM_GEN_HEADERS ${header})
endforeach()
add_custom_target(stiffrt_lcm_cpp DEPENDS ${LCM_GEN_HEADERS})

add_library(stiffrt_lcm_types INTERFACE)
add_dependencies(stiffrt_lcm_types stiffrt_lcm_cpp)
target_include_directories(stiffrt_lcm_types SYSTEM INTERFACE ${LCM_GEN_DIR})
target_link_libraries(stiffrt_lcm_types INTERFACE PkgConfig::LCM)
add_library(stiffrt::lcm_types ALIAS stiffrt_lcm_types)

# --- Java jar of the same types, for lcm-spy (scripts/lcm-spy). Optional.
find_package(Java COMPONENTS Development QUIET)
set(LCM_JAVA_CLASSPATH /usr/share/java/lcm.jar)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND EXISTS ${LCM_JAVA_CLASSPATH})
  set(LCM_JAVA_DIR ${CMAKE_CURRENT_BINARY_DIR}/lcmjava)
  set(STIFFRT_LCM_JAR ${CMAKE_BINARY_DIR}/stiffrt_lcm.jar)
  add_custom_command(
    OUTPUT ${STIFFRT_LCM_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${LCM_JAVA_DIR}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${LCM_JAVA_DIR}/src ${LCM_JAVA_DIR}/classes
    COMMAND ${LCM_GEN} -j --jpath ${LCM_JAVA_DIR}/src ${STIFFRT_LCM_TYPES}
    COMMAND ${CMAKE_COMMAND} -DJAVAC=${Java_JAVAC_EXECUTABLE} -DCLASSPATH=${LCM_JAVA_CLASSPATH}
            -DSRC=${LCM_JAVA_DIR}/src -DOUT=${LCM_JAVA_DIR}/classes
            -P ${CMAKE_CURRENT_SOURCE_DIR}/javac_all.cmake
    COMMAND ${Java_JAR_EXECUTABLE} cf ${STIFFRT_LCM_JAR} -C ${LCM_JAVA_DIR}/classes .
    DEPENDS ${STIFFRT_LCM_TYPES} ${CMAKE_CURRENT_SOURCE_DIR}/javac_all.cmake
    COMMENT "lcm-gen (Java) + javac + jar -> stiffrt_lcm.jar"
    VERBATIM)
  # Built by default so scripts/lcm-spy finds it after a plain build.
  add_custom_target(stiffrt_lcm_jar ALL DEPENDS ${STIFFRT_LCM_JAR})
else()
  message(STATUS "firmware_rt: no JDK (javac/jar) or no ${LCM_JAVA_CLASSPATH}; skipping stiffrt_lcm_jar")
endif()

# --- The library.
# src/ by concern: tick/ (the pipeline and its stages), safety/, telemetry/,
# configuration/, platform/, reporting/ (each folder's README says what it owns).
file(GLOB_RECURSE FIRMWARE_RT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(stiffrt_firmware_rt_lib ${FIRMWARE_RT_SOURCES})
add_library(stiffrt::firmware_rt_lib ALIAS stiffrt_firmware_rt_lib)
add_dependencies(stiffrt_firmware_rt_lib stiffrt_lcm_cpp)  # generated headers before any source
target_include_directories(stiffrt_firmware_rt_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(stiffrt_firmware_rt_lib
  PUBLIC Eigen3::Eigen Threads::Threads stiffrt::lcm_types
  PRIVATE yaml-cpp)

# The loop composes core (controller) and drivers (buses, codecs); it never
# links the simulator (the robot is behind the RobotLink interface).
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(stiffrt_firmware_rt_lib PUBLIC stiffrt::common stiffrt::core stiffrt::drivers
                      PRIVATE nlohmann_json::nlohmann_json)

# --- The in-process simulated robot behind RobotLink: an adapter of its own
# (sim_bus stays free of the runtime, the runtime free of sim_bus). The
# executable and the tests link it.
file(GLOB STIFFRT_SIM_LINK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim_link/src/*.cpp)
add_library(stiffrt_sim_link ${STIFFRT_SIM_LINK_SOURCES})
add_library(stiffrt::sim_link ALIAS stiffrt_sim_link)
target_include_directories(stiffrt_sim_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/sim_link/include)
target_link_libraries(stiffrt_sim_link PUBLIC stiffrt::firmware_rt_lib stiffrt::sim_bus)

# --- The executable. Every apps/*.cpp joins it, so a subcommand file
# (apps/cmd_<name>.cpp) registers itself just by existing.
file(GLOB STIFFRT_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
add_executable(stiffrt ${STIFFRT_APP_SOURCES})
target_link_libraries(stiffrt PRIVATE stiffrt::firmware_rt_lib stiffrt::sim_link stiffrt::replay)
