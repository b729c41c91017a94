// vsplan: the command-line client. A thin shell over vsplan_api: it reads
// files, calls the codecs and core, and prints JSON (indent 2).
//
// Exit codes: 0 ok, 1 I/O error, 2 usage error, 3 invalid input (the error
// body of json_error.h on stderr), 4 a core failure (estimation, or a scenario
// whose truth cannot be rendered: {"code", "message"} on stderr).

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "vsplan/api/estimate_codec.h"
#include "vsplan/api/json_error.h"
#include "vsplan/api/request_codec.h"
#include "vsplan/api/scenario_codec.h"
#include "vsplan/core/pose_estimation.h"

namespace {

enum ExitCode : int { kOk = 0, kIoError = 1, kUsageError = 2, kInvalidInput = 3, kCoreFailure = 4 };

constexpr std::string_view kUsage =
    "usage: vsplan <command> [arguments]\n"
    "\n"
    "commands:\n"
    "  synth SCENARIO.json     print the request a user would send for a scenario file\n"
    "                          (noisy pixels from camera_true, intrinsics from camera_estimate)\n"
    "  estimate REQUEST.json   print the relative pose estimated from a request body;\n"
    "                          \"-\" reads the request from standard input\n"
    "  --help, -h              print this help\n"
    "\n"
    "exit codes: 0 ok, 1 I/O error, 2 usage error, 3 invalid input, 4 estimation failed\n";

void PrintJson(std::ostream& out, const nlohmann::json& value) {
  // Invalid UTF-8 (only possible inside echoed error text) is replaced, not thrown.
  out << value.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
}

int Fail(ExitCode code, const nlohmann::json& body) {
  PrintJson(std::cerr, body);
  return code;
}

// The whole file, or standard input for "-"; nullopt when it cannot be read.
std::optional<std::string> ReadInput(const std::string& path) {
  std::ostringstream text;
  if (path == "-") {
    text << std::cin.rdbuf();
    return text.str();
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) return std::nullopt;
  text << file.rdbuf();
  if (file.bad()) return std::nullopt;
  return text.str();
}

int FailToRead(const std::string& path) {
  return Fail(kIoError, {{"code", "io_error"}, {"message", "cannot read " + path}});
}

int RunSynth(const std::string& scenario_path) {
  const std::optional<std::string> text = ReadInput(scenario_path);
  if (!text) return FailToRead(scenario_path);
  const vsplan::api::ApiResult<vsplan::api::Scenario> scenario = vsplan::api::ParseScenario(*text);
  if (!scenario.ok()) return Fail(kInvalidInput, vsplan::api::EncodeApiErrors(scenario.errors()));
  const vsplan::Result<vsplan::api::PlanRequest> request = vsplan::api::RenderPlanRequest(scenario.value());
  if (!request.ok()) return Fail(kCoreFailure, vsplan::api::EncodeCoreError(request.error()));
  PrintJson(std::cout, vsplan::api::EncodePlanRequest(request.value()));
  return kOk;
}

int RunEstimate(const std::string& request_path) {
  const std::optional<std::string> text = ReadInput(request_path);
  if (!text) return FailToRead(request_path);
  const vsplan::api::ApiResult<vsplan::api::PlanRequest> request = vsplan::api::ParsePlanRequest(*text);
  if (!request.ok()) return Fail(kInvalidInput, vsplan::api::EncodeApiErrors(request.errors()));
  const vsplan::Result<vsplan::RelativePoseEstimate> estimate = vsplan::EstimateRelativePose(request.value().problem);
  if (!estimate.ok()) return Fail(kCoreFailure, vsplan::api::EncodeCoreError(estimate.error()));
  PrintJson(std::cout, vsplan::api::EncodeEstimate(estimate.value()));
  return kOk;
}

int FailUsage(std::string_view problem) {
  std::cerr << "vsplan: " << problem << "\n\n" << kUsage;
  return kUsageError;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return FailUsage("missing command");
  const std::string command = argv[1];
  if (command == "--help" || command == "-h") {
    std::cout << kUsage;
    return kOk;
  }
  if (command != "synth" && command != "estimate") return FailUsage("unknown command " + command);
  if (argc != 3) return FailUsage(command + " takes exactly one file argument");
  return command == "synth" ? RunSynth(argv[2]) : RunEstimate(argv[2]);
}
