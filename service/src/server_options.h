#pragma once
// vsplan-server's settings from flags and environment variables (flags win):
//   --host / VSPLAN_HOST                       default 127.0.0.1
//   --port / VSPLAN_PORT                       default 8080; 0 picks a free port (printed)
//   --threads / VSPLAN_THREADS                 HTTP threads, default: the number of cores
//   --workers / VSPLAN_WORKERS                 planning worker processes, default: the number of cores
//   --max-body-bytes / VSPLAN_MAX_BODY_BYTES   default 1 MiB
//   --plan-store-size / VSPLAN_PLAN_STORE_SIZE default 1000 plans (least recently used dropped)
//   --request-timeout-ms / VSPLAN_REQUEST_TIMEOUT_MS  default 10000
//   --dds-domain / VSPLAN_DDS_DOMAIN           DDS domain id of the executions, default 0
//   --dds-config / VSPLAN_DDS_CONFIG           auto (default: env when CYCLONEDDS_URI is set, else
//                                              loopback), env (Cyclone's CYCLONEDDS_URI, production),
//                                              loopback (127.0.0.1 only, applied in code: tests, demo)
//                                              or none (no DDS: the execution routes answer 503)

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace vsplan::service {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;
  int threads = 1;
  int workers = 1;
  std::size_t max_body_bytes = 1 << 20;
  std::size_t plan_store_size = 1000;
  double request_timeout_ms = 10000.0;
  std::uint32_t dds_domain = 0;
  std::string dds_config = "auto";
};

struct ParsedOptions {
  std::optional<ServerOptions> options;  // nullopt: print `message` and exit 2
  std::string message;
  bool help = false;
};

ParsedOptions ParseServerOptions(int argc, char** argv);
extern const char* const kServerUsage;

}  // namespace vsplan::service
