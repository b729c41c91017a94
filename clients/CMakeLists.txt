add_executable(vsplan cli/main.cc cli/server_client.cc cli/show_command.cc)
target_link_libraries(vsplan PRIVATE vsplan::api vsplan::plot vsplan::core PkgConfig::HTTPLIB vsplan_warnings)

add_subdirectory(robot)
