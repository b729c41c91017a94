# vsplan-robot: the robot-side client (DDS contract from api/dds, control and
# simulation from core).
add_executable(vsplan-robot
  main.cc
  robot_options.cc
  loop_clock.cc
  simulated_robot.cc
  run_log.cc
  ros2_output.cc
  offline_run.cc
  robot_node.cc)
target_link_libraries(vsplan-robot PRIVATE vsplan::api vsplan::dds vsplan::core nlohmann_json::nlohmann_json
  vsplan_warnings)
