find_package(benchmark REQUIRED)
add_executable(vsplan_estimation_bench estimation_bench.cc)
target_link_libraries(vsplan_estimation_bench PRIVATE vsplan::core opencv_core opencv_calib3d
  benchmark::benchmark vsplan_warnings)
