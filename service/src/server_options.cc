#include "server_options.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>
#include <variant>
#include <vector>

#include "vsplan/api/flag_argument.h"

namespace vsplan::service {

namespace {

std::optional<long long> ParseInteger(const std::string& text, long long min, long long max) {
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || value < min || value > max) return std::nullopt;
  return value;
}

std::optional<double> ParseDecimal(const std::string& text, double min, double max) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(value >= min && value <= max)) return std::nullopt;
  return value;
}

// One flag: how to apply a text value (false when it is not valid) and how
// to show the current value.
struct Flag {
  std::string name;
  std::string help;
  std::function<bool(const std::string&, ServerOptions&)> set;
  std::function<std::string(const ServerOptions&)> show;
};

template <class T>
Flag IntegerFlag(std::string name, std::string help, T ServerOptions::*member, long long min, long long max) {
  return {std::move(name), std::move(help),
          [=](const std::string& text, ServerOptions& options) {
            const std::optional<long long> value = ParseInteger(text, min, max);
            if (value) options.*member = static_cast<T>(*value);
            return value.has_value();
          },
          [=](const ServerOptions& options) { return std::to_string(options.*member); }};
}

Flag DecimalFlag(std::string name, std::string help, double ServerOptions::*member, double min, double max) {
  return {std::move(name), std::move(help),
          [=](const std::string& text, ServerOptions& options) {
            const std::optional<double> value = ParseDecimal(text, min, max);
            if (value) options.*member = *value;
            return value.has_value();
          },
          [=](const ServerOptions& options) {
            std::ostringstream text;
            text << options.*member;
            return text.str();
          }};
}

bool ReadTokenFile(const std::string& path, ServerOptions& options) {
  std::ifstream file(path);
  if (!file) return false;
  std::getline(file, options.api_token);
  while (!options.api_token.empty() && std::isspace(static_cast<unsigned char>(options.api_token.back())))
    options.api_token.pop_back();
  return !options.api_token.empty();
}

std::vector<Flag> Flags() {
  constexpr long long kDay = 86400000;
  using O = ServerOptions;
  return {
      {"host", "address to listen on",
       [](const std::string& text, O& o) {
         o.host = text;
         return !text.empty();
       },
       [](const O& o) { return o.host; }},
      IntegerFlag("port", "port to listen on; 0 picks a free port (printed)", &O::port, 0, 65535),
      IntegerFlag("threads", "HTTP threads answering requests (most wait for a worker)", &O::threads, 1, 4096),
      IntegerFlag("workers", "planning worker processes (the default is one per core)", &O::workers, 0, 256),
      IntegerFlag("max-body-bytes", "largest request body, sized or chunked (413 beyond)", &O::max_body_bytes, 1024,
                  1LL << 30),
      IntegerFlag("plan-store-size", "plans kept (least recently used dropped)", &O::plan_store_size, 1, 10000000),
      IntegerFlag("plan-store-bytes", "bytes of plans kept (least recently used dropped)", &O::plan_store_bytes,
                  1 << 20, 1LL << 40),
      DecimalFlag("request-timeout-ms", "time to answer a plan request (503 deadline_exceeded)", &O::request_timeout_ms,
                  1, 3600000),
      DecimalFlag("max-plan-time-ms", "largest planner.time_limit_ms a request may use (smaller ones are kept)",
                  &O::max_plan_time_ms, 1, 3600000),
      IntegerFlag("max-queued-plans", "plan requests waiting for a busy worker (503 overloaded beyond)",
                  &O::max_queued_plans, 0, 100000),
      IntegerFlag("worker-memory-bytes", "address space of each planning worker (RLIMIT_AS; 507 beyond)",
                  &O::worker_memory_bytes, 64LL << 20, 1LL << 44),
      IntegerFlag("max-connections", "open connections (the oldest idle one is closed, else 503)", &O::max_connections,
                  8, 1000000),
      DecimalFlag("header-timeout-ms", "time for a request's head from its first byte (408)", &O::header_timeout_ms, 1,
                  kDay),
      DecimalFlag("body-timeout-ms", "time for a request's body after its head (408)", &O::body_timeout_ms, 1, kDay),
      DecimalFlag("keep-alive-timeout-ms", "idle time of a connection between requests (closed)",
                  &O::keep_alive_timeout_ms, 1, kDay),
      DecimalFlag("write-timeout-ms", "time to send a response (connection closed)", &O::write_timeout_ms, 1, kDay),
      IntegerFlag("max-requests-per-connection", "requests on one connection before it is closed",
                  &O::max_requests_per_connection, 1, 1000000),
      IntegerFlag("max-header-bytes", "largest request head (431 beyond)", &O::max_header_bytes, 8192, 1 << 20),
      IntegerFlag("max-header-fields", "most header fields in a request (431 beyond)", &O::max_header_fields, 8, 10000),
      DecimalFlag("drain-timeout-ms", "time to answer accepted requests after SIGTERM", &O::drain_timeout_ms, 0, kDay),
      {"api-token-file", "file holding the bearer token every route but /healthz and /readyz needs",
       [](const std::string& text, O& o) { return ReadTokenFile(text, o); },
       [](const O&) { return std::string("none; or VSPLAN_API_TOKEN"); }},
      DecimalFlag("rate-limit-rps", "requests per second per client address (429 beyond); 0 = none", &O::rate_limit_rps,
                  0, 1e9),
      DecimalFlag("rate-limit-burst", "requests a client may send at once under the rate limit", &O::rate_limit_burst,
                  1, 1e9),
      IntegerFlag("dds-domain", "DDS domain id of the executions", &O::dds_domain, 0, 232),
      {"dds-config",
       "auto (env when CYCLONEDDS_URI is set, else loopback), env (Cyclone's CYCLONEDDS_URI), loopback "
       "(127.0.0.1 only, applied in code) or none (no DDS: the execution routes answer 503)",
       [](const std::string& text, O& o) {
         o.dds_config = text;
         return text == "auto" || text == "env" || text == "loopback" || text == "none";
       },
       [](const O& o) { return o.dds_config; }},
  };
}

std::string EnvironmentName(const std::string& flag) {
  std::string name = "VSPLAN_";
  for (char c : flag) name += c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return name;
}

ServerOptions Defaults() {
  ServerOptions options;
  options.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return options;
}

}  // namespace

std::string ServerUsage() {
  std::string usage =
      "usage: vsplan-server [--FLAG VALUE | --FLAG=VALUE]...\n"
      "Each flag also reads VSPLAN_<FLAG> from the environment (flags win). Prints\n"
      "{\"listening\": \"http://HOST:PORT\"} on standard output when ready.\n\n";
  const ServerOptions defaults = Defaults();
  for (const Flag& flag : Flags()) {
    usage += "  --" + flag.name + " (" + EnvironmentName(flag.name) + ")\n      " + flag.help + "; default " +
             flag.show(defaults) + "\n";
  }
  return usage;
}

ParsedOptions ParseServerOptions(int argc, char** argv) {
  ServerOptions options = Defaults();
  const std::vector<Flag> flags = Flags();
  if (const char* token = std::getenv("VSPLAN_API_TOKEN"); token != nullptr) options.api_token = token;
  for (const Flag& flag : flags) {
    if (const char* value = std::getenv(EnvironmentName(flag.name).c_str()); value && !flag.set(value, options))
      return {std::nullopt, "invalid " + EnvironmentName(flag.name) + "=" + value};
  }
  for (int i = 1; i < argc; ++i) {
    std::string argument = argv[i];
    if (argument == "--help" || argument == "-h") return {std::nullopt, "", true};
    const auto read = api::ReadFlagArgument(argc, argv, &i);
    if (const auto* problem = std::get_if<std::string>(&read)) return {std::nullopt, *problem};
    const api::FlagArgument& given = std::get<api::FlagArgument>(read);
    const auto flag = std::find_if(flags.begin(), flags.end(), [&](const Flag& f) { return f.name == given.name; });
    if (flag == flags.end()) return {std::nullopt, "unknown flag " + given.flag};
    if (!flag->set(given.value, options))
      return {std::nullopt, "invalid value for " + given.flag + ": " + given.value};
  }
  return {options, ""};
}

}  // namespace vsplan::service
