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
# Everything but main(), as a library the service tests link.
add_library(vsplan_service STATIC
  ${OPENAPI_SOURCE}
  src/server_options.cc
  src/frame_io.cc
  src/planning_worker.cc
  src/worker_pool.cc
  src/plan_store.cc
  src/metrics.cc
  src/problem.cc
  src/request_framer.cc
  src/httplib_adapter.cc
  src/http_front.cc
  src/lane.cc
  src/access_control.cc
  src/http_service.cc
  src/execution_manager.cc
  src/execution_request.cc
  src/execution_routes.cc
  src/execution_plot.cc
)
target_include_directories(vsplan_service PUBLIC src)
target_link_libraries(vsplan_service PUBLIC vsplan::api vsplan::plot vsplan::dds vsplan::core PkgConfig::HTTPLIB Threads::Threads
  nlohmann_json::nlohmann_json PRIVATE vsplan_warnings)
add_executable(vsplan-server src/main.cc)
target_link_libraries(vsplan-server PRIVATE vsplan_service vsplan_warnings)
