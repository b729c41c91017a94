# Executions end to end: vsplan-server and vsplan-robot --sim as separate
# processes over loopback DDS (each test its own domain id), judged from the
# robot's --log against the scenario's truth; and the faults (server killed,
# robot restarted, cancel, a busy robot).
if(NOT TARGET vsplan-robot OR NOT TARGET vsplan-server OR NOT TARGET vsplan)
  return()
endif()
file(GLOB vsplan_execution_test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
add_executable(vsplan_execution_tests ${vsplan_execution_test_sources} execution_test_support.cc
  ${PROJECT_SOURCE_DIR}/tests/robot/robot_test_support.cc)
target_include_directories(vsplan_execution_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/robot)
target_link_libraries(vsplan_execution_tests PRIVATE vsplan::api vsplan::dds vsplan::core PkgConfig::HTTPLIB
  nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main vsplan_warnings)
target_compile_definitions(vsplan_execution_tests PRIVATE
  VSPLAN_TEST_DATA_DIR="${VSPLAN_TEST_DATA_DIR}"
  VSPLAN_ROBOT_PATH="$<TARGET_FILE:vsplan-robot>"
  VSPLAN_SERVER_PATH="$<TARGET_FILE:vsplan-server>"
  VSPLAN_CLI_PATH="$<TARGET_FILE:vsplan>")
add_dependencies(vsplan_execution_tests vsplan-robot vsplan-server vsplan)
gtest_discover_tests(vsplan_execution_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS "executions")
