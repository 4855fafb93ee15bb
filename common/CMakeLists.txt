# stiffrt::common - the small input-hardening pieces every area shares: the
# one bounded reader for files read at start-up, the one strict YAML loader
# (duplicate keys, second documents, null values refused with file and line)
# and strict decimal number parsing for command-line flags.
find_package(yaml-cpp REQUIRED)

# The start-up error base, header-only, shared by every area (error/): at the
# bottom of the layering, so that core, drivers and common itself include down.
add_library(stiffrt_error INTERFACE)
add_library(stiffrt::error ALIAS stiffrt_error)
target_include_directories(stiffrt_error INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/error/include)

file(GLOB STIFFRT_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(stiffrt_common ${STIFFRT_COMMON_SOURCES})
add_library(stiffrt::common ALIAS stiffrt_common)
target_include_directories(stiffrt_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stiffrt_common PUBLIC stiffrt::error yaml-cpp)
set_target_properties(stiffrt_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
