#include "robot_options.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <initializer_list>
#include <map>
#include <numbers>
#include <variant>
#include <vector>

#include "vsplan/api/flag_argument.h"

namespace vsplan::robot {

const char* const kRobotUsage =
    "usage: vsplan-robot --sim SCENARIO.json [--plan PLAN.json] [flags]\n"
    "Tracks a vsplan plan on a robot: the plan's image trajectory on the virtual plane with the\n"
    "tracking law of Shen-Chesi (43) (or classic IBVS or PBVS), or, for a pose-mode plan revision, its\n"
    "camera pose path by the robot's kinematics; over DDS from vsplan-server (contract v2), or from a\n"
    "plan file alone with --plan. The robot is the eye-in-hand simulator of the scenario file.\n"
    "\n"
    "  --robot-id ID          DDS key of this robot (default robot)\n"
    "  --sim SCENARIO.json    simulate the scenario's true camera and scene (its noise too)\n"
    "  --plan PLAN.json       track this plan file without a service (no DDS unless --ros-topic)\n"
    "  --log FILE.jsonl       one JSON line per control step: time_s, R, t (the TRUE camera in the\n"
    "                         execution's start frame, metres), pixels, visible, twist, w, state, the\n"
    "                         kinematic pose, revision, mode, and what the disturbances did\n"
    "  --rate-hz HZ           control rate (default 100)\n"
    "  --law tracking|ibvs|pbvs  Shen-Chesi (43) along the plan (default), classic IBVS to the\n"
    "                         desired features, or classic PBVS from the pose refined from the\n"
    "                         current view to the plan's end pose (camera centre on a straight line)\n"
    "  --depth-source S       depths of Shen-Chesi (44) at the pose refined from the current view\n"
    "                         (current_view, default; the planned pose when that fails) or at\n"
    "                         the planned pose (planned_pose)\n"
    "  --obstacle-guard on|off  keep the camera out of the plan's obstacle spheres from the robot's\n"
    "                         kinematics (the simulator: its odometry), whatever the vision says (default on)\n"
    "  --lambda1, --lambda2   gains (1/s) of the offline clock (default 0.5, 2); the service sends its own\n"
    "  --integral-factor F    on the final reference, the integral gain F x lambda2^2 that follows a\n"
    "                         moving target without lag (default 0.25: critically damped; 0: none)\n"
    "  --max-linear-mps V     twist saturation (default 1)\n"
    "  --max-angular-radps W  (default 1.5708)\n"
    "  --watchdog-periods N   zero twist when no reference for N periods (default 5)\n"
    "  --min-features N       zero twist, lost_features, below N tracked features (default 4)\n"
    "  --convergence-px PX    converged when the removable error is below PX (default 0.2)\n"
    "  --residual-floor-px PX and the error itself below PX + F x the pixel noise seen (default 1)\n"
    "  --residual-noise-factor F                                  (default 2)\n"
    "  --pose-convergence-m M   pose-mode plans: converged within M metres and D degrees of the\n"
    "  --pose-convergence-deg D  plan's end pose by the kinematics (default 0.001, 0.1)\n"
    "  --metres-per-unit A    alpha of Shen-Chesi (44) for a plan that is not metric (default 1)\n"
    "  --max-time-s T         offline: stop after T s of loop time (default 120)\n"
    "  --realtime             offline: run at the wall-clock rate instead of as fast as possible\n"
    "  --sim-seed N           simulator noise seed (default: the scenario's seed + 1)\n"
    "Simulator kinematics (the camera pose relative to the execution's start, reported every period:\n"
    "the true motion through a calibrated arm's errors, core/sim/odometry_model.h):\n"
    "  --kinematics on|off    report it (default on; off: a robot without kinematics)\n"
    "  --odometry-noise-m S   white noise of each report, per axis, metres (default 5e-05)\n"
    "  --odometry-noise-deg S white rotation noise of each report, per axis, degrees (default 0.005)\n"
    "  --odometry-scale-error E  relative error of the displacement since the start (default 0.001)\n"
    "  --odometry-rotation-error-deg A  constant hand-eye rotation error, degrees (default 0.1)\n"
    "  --odometry-offset-error-m D  constant hand-eye translation error, metres (default 0.0005)\n"
    "  --odometry-seed N      seed of the errors' directions and of the noise (default: the\n"
    "                         scenario's seed + 2); all magnitudes 0: the kinematics report the truth\n"
    "Simulator disturbances, for tests and benches; times in seconds since the first execution\n"
    "began (the log's disturbance_time_s), offsets in its start frame (the scenario's initial camera):\n"
    "  --push T:DX,DY,DZ[,RX,RY,RZ]  at time T move the true camera by (DX, DY, DZ) metres and turn\n"
    "                         it by the rotation vector (RX, RY, RZ) degrees about its centre; the\n"
    "                         kinematics see it, as an arm's encoders would (repeatable)\n"
    "  --occlude J:T0:T1      feature J (correspondence index) is not measured from T0 to T1\n"
    "                         (repeatable)\n"
    "  --target-drift VX,VY,VZ  every target point moves at (VX, VY, VZ) m/s; the desired view stays\n"
    "                         the view of the target, so the desired camera moves with it: the log's\n"
    "                         target_offset_m is the offset a judge adds to the scene and the desired pose\n"
    "DDS:\n"
    "  --domain-id N          DDS domain (default 0)\n"
    "  --dds-loopback         apply Cyclone's loopback configuration in code (otherwise\n"
    "                         CYCLONEDDS_URI, the standard configuration)\n"
    "  --ros-topic NAME       ROS 2 geometry_msgs/TwistStamped output (default /<robot-id>/cmd_camvel\n"
    "                         with a service; none disables)\n"
    "  --ros-frame-id NAME    header.frame_id of the ROS 2 twist (default camera_optical_frame)\n"
    "  --help                 this text\n"
    "Each flag also reads VSPLAN_ROBOT_<FLAG> from the environment (VSPLAN_ROBOT_ID for\n"
    "--robot-id; 1 or true for switches); flags win. --push and --occlude take several values\n"
    "separated by ';' and add to the environment's.\n"
    "Exit codes: 0 converged (offline) or stopped by SIGTERM/SIGINT, 1 I/O error, 2 usage,\n"
    "3 invalid scenario or plan, 5 offline run ended without converging, 6 DDS failure.\n";

namespace {

using Setter = std::function<bool(const std::string&, RobotOptions&)>;

std::optional<double> ParseNumber(const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long long> ParseInteger(const std::string& text, long long min, long long max) {
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || value < min || value > max) return std::nullopt;
  return value;
}

Setter PositiveNumber(std::function<double&(RobotOptions&)> field) {
  return [field](const std::string& text, RobotOptions& o) {
    const std::optional<double> value = ParseNumber(text);
    if (!value || *value <= 0.0) return false;
    field(o) = *value;
    return true;
  };
}

Setter NonNegativeNumber(std::function<double&(RobotOptions&)> field) {
  return [field](const std::string& text, RobotOptions& o) {
    const std::optional<double> value = ParseNumber(text);
    if (!value || *value < 0.0) return false;
    field(o) = *value;
    return true;
  };
}

Setter Seed(std::function<std::optional<std::uint64_t>&(RobotOptions&)> field) {
  return [field](const std::string& text, RobotOptions& o) {
    const std::optional<long long> value = ParseInteger(text, 0, (1LL << 62));
    if (value) field(o) = static_cast<std::uint64_t>(*value);
    return value.has_value();
  };
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts(1);
  for (const char c : text) {
    if (c == separator) {
      parts.emplace_back();
    } else {
      parts.back() += c;
    }
  }
  return parts;
}

// Finite numbers separated by commas, as many as `counts` allows.
std::optional<Eigen::VectorXd> ParseNumbers(const std::string& text, std::initializer_list<int> counts) {
  const std::vector<std::string> parts = Split(text, ',');
  if (std::find(counts.begin(), counts.end(), static_cast<int>(parts.size())) == counts.end()) return std::nullopt;
  Eigen::VectorXd values(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::optional<double> value = ParseNumber(parts[i]);
    if (!value) return std::nullopt;
    values(static_cast<Eigen::Index>(i)) = *value;
  }
  return values;
}

// T:DX,DY,DZ[,RXDEG,RYDEG,RZDEG]
std::optional<CameraPush> ParsePush(const std::string& text) {
  const std::vector<std::string> parts = Split(text, ':');
  if (parts.size() != 2) return std::nullopt;
  const std::optional<double> time_s = ParseNumber(parts[0]);
  const std::optional<Eigen::VectorXd> offset = ParseNumbers(parts[1], {3, 6});
  if (!time_s || *time_s < 0.0 || !offset) return std::nullopt;
  CameraPush push{*time_s, offset->head<3>(), Eigen::Vector3d::Zero()};
  if (offset->size() == 6) push.rotation_rad = offset->tail<3>() * (std::numbers::pi / 180.0);
  return push;
}

// J:T0:T1
std::optional<FeatureOcclusion> ParseOcclusion(const std::string& text) {
  const std::vector<std::string> parts = Split(text, ':');
  if (parts.size() != 3) return std::nullopt;
  const std::optional<long long> feature = ParseInteger(parts[0], 0, 100000);
  const std::optional<double> from_s = ParseNumber(parts[1]), until_s = ParseNumber(parts[2]);
  if (!feature || !from_s || !until_s || !(*until_s > *from_s)) return std::nullopt;
  return FeatureOcclusion{static_cast<int>(*feature), *from_s, *until_s};
}

// Each ';'-separated value parsed by `parse` and appended to the list.
template <class Item>
Setter Repeated(std::optional<Item> (*parse)(const std::string&),
                std::function<std::vector<Item>&(RobotOptions&)> list) {
  return [parse, list](const std::string& text, RobotOptions& o) {
    for (const std::string& part : Split(text, ';')) {
      const std::optional<Item> item = parse(part);
      if (!item) return false;
      list(o).push_back(*item);
    }
    return true;
  };
}

Setter Text(std::function<std::string&(RobotOptions&)> field) {
  return [field](const std::string& text, RobotOptions& o) {
    field(o) = text;
    return !text.empty();
  };
}

std::map<std::string, Setter> ValueSetters() {
  return {
      {"robot-id", Text([](RobotOptions& o) -> std::string& { return o.robot_id; })},
      {"sim", Text([](RobotOptions& o) -> std::string& { return o.sim_path; })},
      {"plan", [](const std::string& t, RobotOptions& o) { return !(o.plan_path = t)->empty(); }},
      {"log", [](const std::string& t, RobotOptions& o) { return !(o.log_path = t)->empty(); }},
      {"rate-hz", PositiveNumber([](RobotOptions& o) -> double& { return o.rate_hz; })},
      {"law",
       [](const std::string& t, RobotOptions& o) {
         const std::optional<ControlLaw> law = ParseControlLaw(t);
         if (law) o.controller.law = *law;
         return law.has_value();
       }},
      {"depth-source",
       [](const std::string& t, RobotOptions& o) {
         if (t != "current_view" && t != "planned_pose") return false;
         o.controller.depth_source = t == "current_view" ? DepthSource::kCurrentView : DepthSource::kPlannedPose;
         return true;
       }},
      {"obstacle-guard",
       [](const std::string& t, RobotOptions& o) {
         if (t != "on" && t != "off") return false;
         o.controller.obstacle_guard = t == "on";
         return true;
       }},
      {"lambda1", PositiveNumber([](RobotOptions& o) -> double& { return o.lambda1; })},
      {"lambda2", PositiveNumber([](RobotOptions& o) -> double& { return o.lambda2; })},
      {"integral-factor", NonNegativeNumber([](RobotOptions& o) -> double& { return o.controller.integral_factor; })},
      {"max-linear-mps", PositiveNumber([](RobotOptions& o) -> double& { return o.controller.limits.max_linear_mps; })},
      {"max-angular-radps",
       PositiveNumber([](RobotOptions& o) -> double& { return o.controller.limits.max_angular_radps; })},
      {"watchdog-periods",
       [](const std::string& t, RobotOptions& o) {
         const auto value = ParseInteger(t, 1, 1000);
         if (value) o.watchdog_periods = static_cast<int>(*value);
         return value.has_value();
       }},
      {"min-features",
       [](const std::string& t, RobotOptions& o) {
         const auto value = ParseInteger(t, 1, 100000);
         if (value) o.controller.min_features = static_cast<int>(*value);
         return value.has_value();
       }},
      {"convergence-px", PositiveNumber([](RobotOptions& o) -> double& { return o.controller.convergence_px; })},
      {"residual-floor-px", PositiveNumber([](RobotOptions& o) -> double& { return o.controller.residual_floor_px; })},
      {"residual-noise-factor",
       PositiveNumber([](RobotOptions& o) -> double& { return o.controller.residual_noise_factor; })},
      {"pose-convergence-m",
       PositiveNumber([](RobotOptions& o) -> double& { return o.controller.pose_convergence_m; })},
      {"pose-convergence-deg",
       PositiveNumber([](RobotOptions& o) -> double& { return o.controller.pose_convergence_deg; })},
      {"metres-per-unit", PositiveNumber([](RobotOptions& o) -> double& { return o.metres_per_unit; })},
      {"max-time-s", PositiveNumber([](RobotOptions& o) -> double& { return o.max_time_s; })},
      {"sim-seed", Seed([](RobotOptions& o) -> std::optional<std::uint64_t>& { return o.sim_seed; })},
      {"kinematics",
       [](const std::string& t, RobotOptions& o) {
         if (t != "on" && t != "off") return false;
         o.kinematics = t == "on";
         return true;
       }},
      {"odometry-noise-m", NonNegativeNumber([](RobotOptions& o) -> double& { return o.odometry.noise_m; })},
      {"odometry-noise-deg", NonNegativeNumber([](RobotOptions& o) -> double& { return o.odometry.noise_deg; })},
      {"odometry-scale-error",
       [](const std::string& t, RobotOptions& o) {
         const std::optional<double> value = ParseNumber(t);
         if (!value || std::abs(*value) >= 0.5) return false;
         o.odometry.scale_error = *value;
         return true;
       }},
      {"odometry-rotation-error-deg",
       NonNegativeNumber([](RobotOptions& o) -> double& { return o.odometry.rotation_error_deg; })},
      {"odometry-offset-error-m",
       NonNegativeNumber([](RobotOptions& o) -> double& { return o.odometry.offset_error_m; })},
      {"odometry-seed", Seed([](RobotOptions& o) -> std::optional<std::uint64_t>& { return o.odometry_seed; })},
      {"push", Repeated<CameraPush>(ParsePush,
                                    [](RobotOptions& o) -> std::vector<CameraPush>& { return o.disturbances.pushes; })},
      {"occlude", Repeated<FeatureOcclusion>(
                      ParseOcclusion,
                      [](RobotOptions& o) -> std::vector<FeatureOcclusion>& { return o.disturbances.occlusions; })},
      {"target-drift",
       [](const std::string& t, RobotOptions& o) {
         const std::optional<Eigen::VectorXd> drift = ParseNumbers(t, {3});
         if (drift) o.disturbances.target_drift_mps = drift->head<3>();
         return drift.has_value();
       }},
      {"domain-id",
       [](const std::string& t, RobotOptions& o) {
         const auto value = ParseInteger(t, 0, 230);
         if (value) o.domain_id = static_cast<std::uint32_t>(*value);
         return value.has_value();
       }},
      {"ros-topic", [](const std::string& t, RobotOptions& o) { return !(o.ros_topic = t)->empty(); }},
      {"ros-frame-id", Text([](RobotOptions& o) -> std::string& { return o.ros_frame_id; })},
  };
}

// Switches take no value on the command line; in the environment 1/true or 0/false.
std::map<std::string, bool RobotOptions::*> Switches() {
  return {{"realtime", &RobotOptions::realtime}, {"dds-loopback", &RobotOptions::dds_loopback}};
}

std::string EnvironmentName(const std::string& flag) {
  if (flag == "robot-id") return "VSPLAN_ROBOT_ID";
  std::string name = "VSPLAN_ROBOT_";
  for (char c : flag) name += c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return name;
}

std::optional<bool> ParseSwitch(const std::string& text) {
  if (text == "1" || text == "true") return true;
  if (text == "0" || text == "false" || text.empty()) return false;
  return std::nullopt;
}

std::optional<std::string> ReadEnvironment(RobotOptions& options) {
  for (const auto& [flag, set] : ValueSetters()) {
    if (const char* value = std::getenv(EnvironmentName(flag).c_str()); value && !set(value, options))
      return "invalid " + EnvironmentName(flag) + "=" + value;
  }
  for (const auto& [flag, member] : Switches()) {
    const char* value = std::getenv(EnvironmentName(flag).c_str());
    if (!value) continue;
    const std::optional<bool> on = ParseSwitch(value);
    if (!on) return "invalid " + EnvironmentName(flag) + "=" + value;
    options.*member = *on;
  }
  return std::nullopt;
}

}  // namespace

ParsedRobotOptions ParseRobotOptions(int argc, char** argv) {
  RobotOptions options;
  if (std::optional<std::string> problem = ReadEnvironment(options)) return {std::nullopt, *problem};
  const std::map<std::string, Setter> setters = ValueSetters();
  const std::map<std::string, bool RobotOptions::*> switches = Switches();
  for (int i = 1; i < argc; ++i) {
    std::string argument = argv[i];
    if (argument == "--help" || argument == "-h") return {std::nullopt, "", true};
    if (argument.rfind("--", 0) != 0) return {std::nullopt, "unexpected argument " + argument};
    if (const auto s = switches.find(argument.substr(2)); s != switches.end()) {
      options.*(s->second) = true;
      continue;
    }
    const auto read = api::ReadFlagArgument(argc, argv, &i);
    if (const auto* problem = std::get_if<std::string>(&read)) return {std::nullopt, *problem};
    const api::FlagArgument& given = std::get<api::FlagArgument>(read);
    const auto setter = setters.find(given.name);
    if (setter == setters.end()) return {std::nullopt, "unknown flag " + given.flag};
    if (!setter->second(given.value, options))
      return {std::nullopt, "invalid value for " + given.flag + ": " + given.value};
  }
  if (options.sim_path.empty()) return {std::nullopt, "--sim SCENARIO.json is required (the simulator is the robot)"};
  if (const std::optional<std::string> problem = ValidateOdometryErrors(options.odometry))
    return {std::nullopt, *problem};
  if (const std::optional<std::string> problem = ValidateDisturbances(options.disturbances))
    return {std::nullopt, *problem};
  return {options, ""};
}

}  // namespace vsplan::robot
