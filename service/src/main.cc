// vsplan-server: the HTTP/JSON planning service. Starts the
// planning worker processes, serves the v1 routes (http_service.h) and stops
// cleanly on SIGTERM or SIGINT: requests in flight finish, then the workers
// are closed and the process exits 0. Run as `vsplan-server --worker-fd=N`
// it is a planning worker (planning_worker.h), which the server starts itself.

// Eigen (through execution_manager.h) before httplib.h, whose <resolv.h>
// defines a _res macro that breaks Eigen's product kernels.
#include "execution_manager.h"
// clang-format off
#include <httplib.h>
// clang-format on
#include <signal.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "http_service.h"
#include "planning_worker.h"
#include "server_options.h"

namespace {

using namespace vsplan::service;

std::string SelfExecutable() {
  char path[PATH_MAX];
  const ssize_t length = ::readlink("/proc/self/exe", path, sizeof path - 1);
  if (length <= 0) return "/proc/self/exe";
  path[length] = '\0';
  return path;
}

sigset_t TerminationSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  return signals;
}

// The DDS side of the executions (null with --dds-config none, or when DDS
// cannot start: the server still plans, the execution routes answer 503).
std::unique_ptr<ExecutionManager> StartExecutions(const ServerOptions& options, Metrics& metrics) {
  if (options.dds_config == "none") return nullptr;
  vsplan::dds::DomainOptions domain{options.dds_domain, std::nullopt};
  // auto: never discover over a network nobody configured.
  const char* uri = std::getenv("CYCLONEDDS_URI");
  const bool loopback =
      options.dds_config == "loopback" || (options.dds_config == "auto" && (uri == nullptr || *uri == '\0'));
  if (loopback) domain.config_xml = vsplan::dds::LoopbackConfigXml();
  std::string error;
  std::unique_ptr<ExecutionManager> manager = ExecutionManager::Create(domain, metrics, &error);
  if (!manager) std::fprintf(stderr, "vsplan-server: DDS unavailable, executions disabled: %s\n", error.c_str());
  return manager;
}

int Serve(const ServerOptions& options) {
  ::signal(SIGPIPE, SIG_IGN);
  // Every thread inherits the blocked set; one thread takes the signals.
  const sigset_t signals = TerminationSignals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  WorkerPool pool(SelfExecutable(), options.workers);
  PlanStore store(options.plan_store_size);
  Metrics metrics;
  std::unique_ptr<ExecutionManager> executions = StartExecutions(options, metrics);
  ExecutionRoutes execution_routes(store, executions.get());
  httplib::Server server;
  HttpService service(options, pool, store, metrics, &execution_routes);
  service.Register(server);
  const int port = options.port == 0 ? server.bind_to_any_port(options.host) : options.port;
  if (port <= 0 || (options.port != 0 && !server.bind_to_port(options.host, port))) {
    std::fprintf(stderr, "vsplan-server: cannot listen on %s:%d\n", options.host.c_str(), options.port);
    pool.Shutdown();
    return 1;
  }
  std::printf("{\"listening\": \"http://%s:%d\"}\n", options.host.c_str(), port);
  std::fflush(stdout);
  std::thread stopper([&] {
    int signal = 0;
    sigwait(&signals, &signal);
    server.stop();  // requests in flight finish; listen_after_bind returns
  });
  server.listen_after_bind();
  ::kill(::getpid(), SIGTERM);  // wakes the stopper if listening ended otherwise
  stopper.join();
  if (executions) executions->Shutdown();  // ABORT to every robot still tracking
  pool.Shutdown();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strncmp(argv[1], "--worker-fd=", 12) == 0) return RunPlanningWorker(std::atoi(argv[1] + 12));
  const ParsedOptions parsed = ParseServerOptions(argc, argv);
  if (parsed.help) {
    std::fputs(kServerUsage, stdout);
    return 0;
  }
  if (!parsed.options) {
    std::fprintf(stderr, "vsplan-server: %s\n\n%s", parsed.message.c_str(), kServerUsage);
    return 2;
  }
  return Serve(*parsed.options);
}
