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

# The ray-by-ray comparison of the SFR marches with the fixed 1e-5 m
# reference on every shipped arm and on issue 23's measurement case (prints a
# table; docs/benchmarks.md).
add_executable(sfr_march_accuracy sfr_march_accuracy.cpp ../core/test_models.cpp)
target_link_libraries(sfr_march_accuracy PRIVATE stiffrt::core)
target_compile_definitions(sfr_march_accuracy PRIVATE STIFFRT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
