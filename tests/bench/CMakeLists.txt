find_package(benchmark REQUIRED)
add_executable(vsplan_estimation_bench estimation_bench.cc)
target_link_libraries(vsplan_estimation_bench PRIVATE vsplan::core_internal opencv_core opencv_calib3d
  benchmark::benchmark vsplan_warnings)

# Planning quality on a seeded random set of hard scenes (a report, not a timing).
add_executable(vsplan_planning_quality planning_quality.cc)
target_link_libraries(vsplan_planning_quality PRIVATE vsplan::core_internal vsplan_warnings)

# Planning speed per planner on the public scenarios (Google Benchmark).
add_executable(vsplan_planning_bench planning_bench.cc)
target_link_libraries(vsplan_planning_bench PRIVATE vsplan::api vsplan::core benchmark::benchmark vsplan_warnings)
target_compile_definitions(vsplan_planning_bench PRIVATE
  VSPLAN_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/tests/data/scenarios")
