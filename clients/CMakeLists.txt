add_executable(vsplan cli/main.cc)
target_link_libraries(vsplan PRIVATE vsplan::api vsplan::core vsplan_warnings)
