#include "show_command.h"

#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "vsplan/api/json_error.h"
#include "vsplan/api/plot/plan_plot.h"

namespace {

enum ExitCode : int { kOk = 0, kIoError = 1, kUsageError = 2, kInvalidInput = 3 };

constexpr std::string_view kShowUsage =
    "usage: vsplan show PLAN.json --svg FILE [--view image|path|both]\n"
    "  draw a plan (as written by `vsplan plan`) as SVG: the image with every feature's\n"
    "  planned trajectory, and the 3D camera path; \"-\" reads the plan from standard\n"
    "  input or writes the SVG to standard output; --view: the image, the path or both\n"
    "  (default both)\n";

struct ShowArguments {
  std::string plan_path;
  std::string svg_path;
  vsplan::api::PlotView view = vsplan::api::PlotView::kBoth;
};

int FailUsage(std::string_view problem) {
  std::cerr << "vsplan show: " << problem << "\n\n" << kShowUsage;
  return kUsageError;
}

int Fail(ExitCode code, const nlohmann::json& body) {
  std::cerr << body.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  return code;
}

int FailInvalid(std::string_view code, std::string pointer, std::string message) {
  return Fail(kInvalidInput, vsplan::api::EncodeApiErrors(
                                 {vsplan::api::ApiError{std::string(code), std::move(pointer), std::move(message)}}));
}

// Parses "PLAN --svg FILE [--view V]" after argv[1]; the usage error's text otherwise.
std::optional<ShowArguments> ParseShowArguments(int argc, char** argv, std::string& problem) {
  ShowArguments arguments;
  bool have_plan = false, have_svg = false;
  for (int i = 2; i < argc; ++i) {
    const std::string argument = argv[i];
    if ((argument == "--svg" || argument == "--view") && i + 1 < argc) {
      const std::string value = argv[++i];
      if (argument == "--svg") {
        arguments.svg_path = value;
        have_svg = true;
        continue;
      }
      const std::optional<vsplan::api::PlotView> view = vsplan::api::ParsePlotView(value);
      if (!view) {
        problem = "--view takes image, path or both, got " + value;
        return std::nullopt;
      }
      arguments.view = *view;
    } else if (!have_plan && (argument.empty() || argument[0] != '-' || argument == "-")) {
      arguments.plan_path = argument;
      have_plan = true;
    } else {
      problem = "unexpected argument " + argument;
      return std::nullopt;
    }
  }
  if (!have_plan || !have_svg) {
    problem = have_plan ? "--svg FILE is required" : "show takes a plan file";
    return std::nullopt;
  }
  return arguments;
}

std::optional<std::string> ReadAll(const std::string& path) {
  if (path == "-") return std::string(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  std::ifstream file(path, std::ios::binary);
  if (!file) return std::nullopt;
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) return std::nullopt;
  return text;
}

bool WriteAll(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    std::cout.flush();
    return static_cast<bool>(std::cout);
  }
  std::ofstream file(path, std::ios::binary);
  file << text;
  file.close();
  return static_cast<bool>(file);
}

// A plan of plan_codec.h has at least these two members; anything else is
// drawn as far as it goes.
bool LooksLikePlan(const nlohmann::json& document, std::string& pointer) {
  if (!document.is_object()) return false;
  const auto status = document.find("status");
  if (status == document.end() || !status->is_string()) {
    pointer = "/status";
    return false;
  }
  const auto camera = document.find("camera");
  if (camera == document.end() || !camera->is_object()) {
    pointer = "/camera";
    return false;
  }
  return true;
}

}  // namespace

int RunShow(int argc, char** argv) {
  std::string problem;
  const std::optional<ShowArguments> arguments = ParseShowArguments(argc, argv, problem);
  if (!arguments) return FailUsage(problem);
  const std::optional<std::string> text = ReadAll(arguments->plan_path);
  if (!text) return Fail(kIoError, {{"code", "io_error"}, {"message", "cannot read " + arguments->plan_path}});
  const nlohmann::json plan = nlohmann::json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (plan.is_discarded()) return FailInvalid(vsplan::api::error_codes::kInvalidJson, "", "the plan is not JSON");
  std::string pointer;
  if (!LooksLikePlan(plan, pointer)) {
    return FailInvalid(
        vsplan::api::error_codes::kWrongType, pointer,
        pointer.empty() ? "the plan must be a JSON object" : pointer + " is missing or of the wrong type: not a plan");
  }
  if (!WriteAll(arguments->svg_path, vsplan::api::RenderPlanSvg(plan, arguments->view))) {
    return Fail(kIoError, {{"code", "io_error"}, {"message", "cannot write " + arguments->svg_path}});
  }
  return kOk;
}
