# Benchmarks (Google Benchmark): one executable per file, bench_<name>. They print figures
# and are never run by ctest; scripts/bench.sh builds (target `benchmarks`) and runs them on
# demand. Not part of the default build: the README test command never runs them.
add_custom_target(benchmarks)
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(_b IN LISTS _benches)
  get_filename_component(_name ${_b} NAME_WE)
  add_executable(${_name} EXCLUDE_FROM_ALL ${_b})
  add_dependencies(benchmarks ${_name})
  target_link_libraries(${_name} PRIVATE sloper4d_core s4d_testsupport benchmark::benchmark benchmark::benchmark_main)
  target_link_libraries(${_name} PRIVATE pcl_io opencv_videoio)  # for side-by-side baselines
endforeach()
