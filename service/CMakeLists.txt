# vsplan-server: the HTTP/JSON planning service, a thin shell around core and
# the api codecs. Plans run in single-threaded worker processes (the same
# binary started with --worker-fd) so that no solver fault can take the
# server down.
set(OPENAPI_YAML ${PROJECT_SOURCE_DIR}/api/openapi.yaml)
set(OPENAPI_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/openapi_embedded.cc)
add_custom_command(OUTPUT ${OPENAPI_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${OPENAPI_YAML} -DOUTPUT=${OPENAPI_SOURCE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_openapi.cmake
  DEPENDS ${OPENAPI_YAML} ${CMAKE_CURRENT_SOURCE_DIR}/embed_openapi.cmake
  COMMENT "Embedding api/openapi.yaml")
find_package(Threads REQUIRED)
add_executable(vsplan-server
  ${OPENAPI_SOURCE}
  src/main.cc
  src/server_options.cc
  src/frame_io.cc
  src/planning_worker.cc
  src/worker_pool.cc
  src/plan_store.cc
  src/metrics.cc
  src/problem.cc
  src/http_service.cc
  src/execution_manager.cc
  src/execution_request.cc
  src/execution_routes.cc
  src/execution_plot.cc
)
target_link_libraries(vsplan-server PRIVATE vsplan::api vsplan::plot vsplan::dds vsplan::core PkgConfig::HTTPLIB Threads::Threads
  nlohmann_json::nlohmann_json vsplan_warnings)
