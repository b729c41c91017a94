#include "remote_plan.h"

#include <httplib.h>

namespace vsplan::cli {

std::optional<RemoteAnswer> PostPlan(const std::string& server_url, const std::string& request_body,
                                     std::string* error) {
  std::string base = server_url;
  while (!base.empty() && base.back() == '/') base.pop_back();
  httplib::Client client(base);
  if (!client.is_valid()) {
    *error = "not a server URL: " + server_url;
    return std::nullopt;
  }
  client.set_tcp_nodelay(true);
  client.set_connection_timeout(5, 0);
  client.set_read_timeout(600, 0);
  const httplib::Result result = client.Post("/v1/plans", request_body, "application/json");
  if (!result) {
    *error = "cannot reach " + server_url + ": " + httplib::to_string(result.error());
    return std::nullopt;
  }
  return RemoteAnswer{result->status, result->body};
}

}  // namespace vsplan::cli
