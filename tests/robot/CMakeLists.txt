# vsplan-robot against the public scenarios (judged from its --log) and over
# loopback DDS with a second process in the service's role.
if(NOT TARGET vsplan-robot)
  return()
endif()
file(GLOB vsplan_robot_test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
add_executable(vsplan_robot_tests ${vsplan_robot_test_sources} robot_test_support.cc)
target_link_libraries(vsplan_robot_tests PRIVATE vsplan::api vsplan::dds vsplan::core nlohmann_json::nlohmann_json
  GTest::gtest GTest::gtest_main vsplan_warnings)
target_compile_definitions(vsplan_robot_tests PRIVATE
  VSPLAN_TEST_DATA_DIR="${VSPLAN_TEST_DATA_DIR}"
  VSPLAN_ROBOT_PATH="$<TARGET_FILE:vsplan-robot>")
add_dependencies(vsplan_robot_tests vsplan-robot)
gtest_discover_tests(vsplan_robot_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS "robot")
