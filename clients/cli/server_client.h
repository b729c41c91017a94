#pragma once
// The CLI's requests to a vsplan-server (`vsplan plan --server URL`,
// `vsplan health --server URL`), with TCP_NODELAY on (docs/dependencies.md
// §3.4).

#include <optional>
#include <string>

namespace vsplan::cli {

struct ServerAnswer {
  int status = 0;    // HTTP status
  std::string body;  // the plan (201), a problem+json body, or the route's text
};

// POST `body` as application/json to `path` (e.g. "/v1/plans"). nullopt
// when the server cannot be reached (connection refused, bad URL, timeout);
// `error` then says why.
std::optional<ServerAnswer> PostJson(const std::string& server_url, const std::string& path, const std::string& body,
                                     std::string* error);

// GET `path`, with a short read timeout (a health probe). nullopt as above.
std::optional<ServerAnswer> Get(const std::string& server_url, const std::string& path, double timeout_s,
                                std::string* error);

}  // namespace vsplan::cli
