# vsplan_api: the wire contract (JSON codecs between the wire and core types).
add_library(vsplan_api
  src/json_error.cc
  src/json_fields.cc
  src/json_parse.cc
  src/camera_codec.cc
  src/plan_options_codec.cc
  src/scenario_codec.cc
  src/request_codec.cc
  src/estimate_codec.cc
  src/plan_conversion.cc
  src/plan_codec.cc
  src/plan_plot.cc
  src/tracked_plan_codec.cc
)
add_library(vsplan::api ALIAS vsplan_api)
target_include_directories(vsplan_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsplan_api PUBLIC vsplan::core nlohmann_json::nlohmann_json PRIVATE vsplan_warnings)

# The DDS contract with the robots (Cyclone DDS); not part of the fuzz build.
if(NOT VSPLAN_FUZZ)
  add_subdirectory(dds)
endif()
