# A program built against an installed stiffrt, as any other project would:
#   cmake -B build -DCMAKE_PREFIX_PATH=/path/to/prefix   (not needed for /usr)
#   cmake --build build && build/stiffrt_sigma
cmake_minimum_required(VERSION 3.22)
project(stiffrt_consumer LANGUAGES CXX)

find_package(stiffrt 0.1 REQUIRED)

add_executable(stiffrt_sigma stiffrt_sigma.cpp)
target_compile_features(stiffrt_sigma PRIVATE cxx_std_20)
target_link_libraries(stiffrt_sigma PRIVATE stiffrt::core)
# Where the installed robot models are, as the package config says.
target_compile_definitions(stiffrt_sigma PRIVATE STIFFRT_DATA_DIR="${stiffrt_DATA_DIR}")
