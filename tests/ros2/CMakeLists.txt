# vsplan-robot's ROS 2 twist output against a plain DDS subscriber built from
# ROS 2's message definitions only: this binary links Cyclone DDS and
# GoogleTest, not vsplan_dds (whose generated types would be the robot's own).
if(NOT TARGET vsplan-robot OR NOT TARGET vsplan)
  return()
endif()
find_package(CycloneDDS 0.10 REQUIRED)
idlc_generate(TARGET vsplan_ros2_test_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/ros2_geometry_msgs.idl
  WARNINGS no-implicit-extensibility)
add_executable(vsplan_ros2_tests ros2_twist_test.cc)
target_link_libraries(vsplan_ros2_tests PRIVATE vsplan_ros2_test_idl CycloneDDS::ddsc GTest::gtest GTest::gtest_main
  vsplan_warnings)
target_compile_definitions(vsplan_ros2_tests PRIVATE
  VSPLAN_TEST_DATA_DIR="${VSPLAN_TEST_DATA_DIR}"
  VSPLAN_CLI_PATH="$<TARGET_FILE:vsplan>"
  VSPLAN_ROBOT_PATH="$<TARGET_FILE:vsplan-robot>")
add_dependencies(vsplan_ros2_tests vsplan-robot vsplan)
gtest_discover_tests(vsplan_ros2_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS "robot")
