add_executable(stiffrt-can stiffrt_can.cpp)
target_link_libraries(stiffrt-can PRIVATE stiffrt::drivers stiffrt::common)
