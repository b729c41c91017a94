#include "vsplan/api/json_error.h"

#include "json_fields.h"

namespace vsplan::api {
namespace {

internal::Json WriteError(const ApiError& error) {
  return {{"code", error.code}, {"field", error.pointer}, {"message", error.message}};
}

}  // namespace

ApiError ApiErrorFromCore(const Error& error) {
  std::string message = error.field.empty() ? error.message : error.field + ": " + error.message;
  return ApiError{std::string(ErrorCodeName(error.code)), error.field, std::move(message)};
}

nlohmann::json EncodeApiErrors(const std::vector<ApiError>& errors) {
  VSPLAN_CHECK(!errors.empty());
  internal::Json body = WriteError(errors.front());
  internal::Json all = internal::Json::array();
  for (const ApiError& error : errors) all.push_back(WriteError(error));
  body["errors"] = std::move(all);
  return body;
}

nlohmann::json EncodeCoreError(const Error& error) {
  if (!error.field.empty()) return EncodeApiErrors({ApiErrorFromCore(error)});
  return {{"code", std::string(ErrorCodeName(error.code))}, {"message", error.message}};
}

}  // namespace vsplan::api
