# Benchmarks (Google Benchmark), built with -DTROCHLEA_BUILD_BENCH=ON. Run Release builds on an idle core.
# Every bench_<name>.cpp here becomes its own executable bench_<name>, linked against the knee library and all below it.
find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE trochlea_knee benchmark::benchmark)
  if(name STREQUAL "bench_mpfl")
    target_link_libraries(${name} PRIVATE trochlea_studies)
  endif()
  target_compile_definitions(${name} PRIVATE TROCHLEA_SHARED_DIR="${TROCHLEA_SHARED_DIR}")
endforeach()
