# vsplan_dds: the DDS contract (idl/) and the plumbing both sides use, as
# RAII wrappers over Cyclone DDS's C API (Debian has no C++ binding). The C
# types idlc generates stay private to this library: its public headers show
# plain C++ messages only, so the service and vsplan-robot link it without
# compiling the generated sources again.
find_package(CycloneDDS 0.10 REQUIRED)

idlc_generate(TARGET vsplan_dds_idl
  FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/vsplan_tracking.idl ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros2_twist_stamped.idl)

add_library(vsplan_dds STATIC
  src/participant.cc
  src/qos.cc
  src/messages.cc
  src/sample_codec.cc
  src/endpoints.cc)
add_library(vsplan::dds ALIAS vsplan_dds)
target_include_directories(vsplan_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vsplan_dds PUBLIC vsplan::core CycloneDDS::ddsc PRIVATE vsplan_dds_idl vsplan_warnings)
