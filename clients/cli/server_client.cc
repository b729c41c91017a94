#include "server_client.h"

#include <httplib.h>

#include <cmath>

namespace vsplan::cli {

namespace {

// A client for the URL, or nullopt (with `error`) when it is not one.
std::optional<httplib::Client> ClientOf(const std::string& server_url, double read_timeout_s, std::string* error) {
  std::string base = server_url;
  while (!base.empty() && base.back() == '/') base.pop_back();
  std::optional<httplib::Client> client(std::in_place, base);
  if (!client->is_valid()) {
    *error = "not a server URL: " + server_url;
    return std::nullopt;
  }
  client->set_tcp_nodelay(true);
  client->set_connection_timeout(5, 0);
  const double seconds = std::floor(read_timeout_s);
  client->set_read_timeout(static_cast<time_t>(seconds), static_cast<time_t>((read_timeout_s - seconds) * 1e6));
  return client;
}

std::optional<ServerAnswer> AnswerOf(const httplib::Result& result, const std::string& server_url, std::string* error) {
  if (!result) {
    *error = "cannot reach " + server_url + ": " + httplib::to_string(result.error());
    return std::nullopt;
  }
  return ServerAnswer{result->status, result->body};
}

}  // namespace

std::optional<ServerAnswer> PostJson(const std::string& server_url, const std::string& path, const std::string& body,
                                     std::string* error) {
  std::optional<httplib::Client> client = ClientOf(server_url, 600.0, error);
  if (!client) return std::nullopt;
  return AnswerOf(client->Post(path, body, "application/json"), server_url, error);
}

std::optional<ServerAnswer> Get(const std::string& server_url, const std::string& path, double timeout_s,
                                std::string* error) {
  std::optional<httplib::Client> client = ClientOf(server_url, timeout_s, error);
  if (!client) return std::nullopt;
  return AnswerOf(client->Get(path), server_url, error);
}

}  // namespace vsplan::cli
