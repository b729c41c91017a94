#include "server_options.h"

#include <cstdlib>
#include <functional>
#include <map>
#include <thread>

namespace vsplan::service {

const char* const kServerUsage =
    "usage: vsplan-server [--host H] [--port P] [--threads N] [--workers N] [--max-body-bytes B]\n"
    "                     [--plan-store-size N] [--request-timeout-ms MS]\n"
    "                     [--dds-domain ID] [--dds-config auto|env|loopback|none]\n"
    "Each flag also reads VSPLAN_<FLAG> from the environment (flags win); --port 0 picks a free\n"
    "port. Prints {\"listening\": \"http://HOST:PORT\"} on standard output when ready.\n";

namespace {

std::optional<long long> ParseInteger(const std::string& text, long long min, long long max) {
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || value < min || value > max) return std::nullopt;
  return value;
}

// One setting: how to apply a text value; false when it is not valid.
using Setter = std::function<bool(const std::string&, ServerOptions&)>;

template <class T>
Setter IntegerSetter(T ServerOptions::*member, long long min, long long max) {
  return [=](const std::string& text, ServerOptions& options) {
    const std::optional<long long> value = ParseInteger(text, min, max);
    if (value) options.*member = static_cast<T>(*value);
    return value.has_value();
  };
}

std::map<std::string, Setter> Setters() {
  return {
      {"host",
       [](const std::string& text, ServerOptions& o) {
         o.host = text;
         return !text.empty();
       }},
      {"port", IntegerSetter(&ServerOptions::port, 0, 65535)},
      {"threads", IntegerSetter(&ServerOptions::threads, 1, 1024)},
      {"workers", IntegerSetter(&ServerOptions::workers, 0, 256)},
      {"max-body-bytes", IntegerSetter(&ServerOptions::max_body_bytes, 1024, 1LL << 30)},
      {"plan-store-size", IntegerSetter(&ServerOptions::plan_store_size, 1, 10000000)},
      {"dds-domain", IntegerSetter(&ServerOptions::dds_domain, 0, 232)},
      {"dds-config",
       [](const std::string& text, ServerOptions& o) {
         o.dds_config = text;
         return text == "auto" || text == "env" || text == "loopback" || text == "none";
       }},
      {"request-timeout-ms",
       [](const std::string& text, ServerOptions& o) {
         const std::optional<long long> value = ParseInteger(text, 1, 3600000);
         if (value) o.request_timeout_ms = static_cast<double>(*value);
         return value.has_value();
       }},
  };
}

std::string EnvironmentName(const std::string& flag) {
  std::string name = "VSPLAN_";
  for (char c : flag) name += c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return name;
}

}  // namespace

ParsedOptions ParseServerOptions(int argc, char** argv) {
  ServerOptions options;
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  options.threads = cores;
  options.workers = cores;
  const std::map<std::string, Setter> setters = Setters();
  for (const auto& [flag, set] : setters) {
    if (const char* value = std::getenv(EnvironmentName(flag).c_str()); value && !set(value, options))
      return {std::nullopt, "invalid " + EnvironmentName(flag) + "=" + value};
  }
  for (int i = 1; i < argc; ++i) {
    std::string argument = argv[i];
    if (argument == "--help" || argument == "-h") return {std::nullopt, "", true};
    std::string value;
    if (const size_t equals = argument.find('='); equals != std::string::npos) {
      value = argument.substr(equals + 1);
      argument = argument.substr(0, equals);
    } else if (i + 1 < argc) {
      value = argv[++i];
    } else {
      return {std::nullopt, argument + " needs a value"};
    }
    if (argument.rfind("--", 0) != 0) return {std::nullopt, "unexpected argument " + argument};
    const auto setter = setters.find(argument.substr(2));
    if (setter == setters.end()) return {std::nullopt, "unknown flag " + argument};
    if (!setter->second(value, options)) return {std::nullopt, "invalid value for " + argument + ": " + value};
  }
  return {options, ""};
}

}  // namespace vsplan::service
