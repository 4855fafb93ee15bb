# Benchmarks (Google Benchmark): every bench_*.cpp is its own program. Run
# them from a Release build; they are not ctest tests and assert nothing.
find_package(benchmark REQUIRED)
find_package(KDLReference)

file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE benchmark::benchmark_main)
  foreach(lib stiffrt::core stiffrt::drivers stiffrt::sim_bus stiffrt::firmware_rt_lib stiffrt::kdl_reference)
    if(TARGET ${lib})
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
  target_compile_definitions(${name} PRIVATE STIFFRT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endforeach()
