#pragma once
// `vsplan plan --server URL`: the request sent to a vsplan-server's
// POST /v1/plans instead of planning in-process.

#include <optional>
#include <string>

namespace vsplan::cli {

struct RemoteAnswer {
  int status = 0;    // HTTP status
  std::string body;  // the plan (201) or a problem+json body
};

// nullopt when the server cannot be reached (connection refused, bad URL,
// timeout); `error` then says why.
std::optional<RemoteAnswer> PostPlan(const std::string& server_url, const std::string& request_body,
                                     std::string* error);

}  // namespace vsplan::cli
