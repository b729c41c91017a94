#include "robot_test_support.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <utility>

#include "vsplan/api/plan_codec.h"
#include "vsplan/api/plan_conversion.h"
#include "vsplan/core/control/feature_depth.h"
#include "vsplan/core/sim/synthetic_scene.h"

extern char** environ;

namespace vsplan::robot_test {

namespace {

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

Eigen::Vector3d Vector3(const nlohmann::json& json) {
  return {json[0].get<double>(), json[1].get<double>(), json[2].get<double>()};
}

Eigen::Matrix3d Rows(const nlohmann::json& json) {
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i) R.row(i) = Vector3(json[i]).transpose();
  return R;
}

// As check_robot.py: the point's denominator Z + xi rho > 0, and its pixel in
// [-0.5, size - 0.5] and outside the dead zone.
bool InImage(const UnifiedCamera& camera, const Eigen::Vector3d& p_camera) {
  if (!(p_camera.z() + camera.xi() * p_camera.norm() > 0.0)) return false;
  const std::optional<Eigen::Vector2d> pixel = camera.Project(p_camera);
  if (!pixel || !camera.IsInImage(*pixel)) return false;
  const CameraIntrinsics& c = camera.intrinsics();
  return c.dead_zone_radius_px <= 0.0 || (*pixel - Eigen::Vector2d(c.cx, c.cy)).norm() >= c.dead_zone_radius_px;
}

double NoiseMagnitude(const SyntheticScene& scene) {
  return scene.noise.distribution == NoiseDistribution::kNone ? 0.0 : scene.noise.magnitude_px;
}

}  // namespace

std::filesystem::path ScenarioPath(const std::string& name) {
  return std::filesystem::path(VSPLAN_TEST_DATA_DIR) / "scenarios" / (name + ".json");
}

api::Scenario LoadScenario(const std::string& name) {
  api::ApiResult<api::Scenario> scenario = api::ParseScenario(ReadText(ScenarioPath(name)));
  if (!scenario.ok()) throw std::runtime_error("bad scenario " + name);
  return std::move(scenario).value();
}

std::filesystem::path WriteNoiseFreeScenario(const std::string& name, const std::filesystem::path& directory) {
  nlohmann::json json = nlohmann::json::parse(ReadText(ScenarioPath(name)));
  json["noise_px"] = {{"distribution", "none"}, {"magnitude", 0.0}, {"seed", 1}};
  const std::filesystem::path path = directory / (name + "-noise-free.json");
  std::ofstream(path) << json.dump(1);
  return path;
}

PlannedScenario PlanScenario(const api::Scenario& scenario, PlannerMethod method) {
  Result<api::PlanRequest> request = api::RenderPlanRequest(scenario);
  if (!request.ok()) throw std::runtime_error(request.error().message);
  PlannerOptions options = api::ToPlannerOptions(request->planner);
  options.method = method;
  if (method != PlannerMethod::kPbvs) options.rotation_degree = options.translation_degree = 2;
  Result<PlanningRun> run = EstimateAndPlan(request->problem, api::ToPlanConstraints(request->constraints), options);
  if (!run.ok()) throw std::runtime_error(run.error().message);
  return {std::move(request).value(), std::move(run).value()};
}

void WritePlan(const PlanningRun& run, const std::filesystem::path& path) {
  std::ofstream(path) << api::EncodePlan(run).dump();
}

TrackedPlan TrackedPlanOf(const PlanningRun& run) {
  TrackedPlan tracked{run.plan.path, run.plan.motion, run.scene, 1.0, run.constraints.obstacles};
  if (const std::optional<std::string> problem = ValidateTrackedPlan(tracked)) throw std::runtime_error(*problem);
  return tracked;
}

std::filesystem::path TemporaryDirectory(const std::string& name) {
  const char* base = std::getenv("TMPDIR");
  std::filesystem::path path =
      std::filesystem::path(base ? base : "/tmp") / ("vsplan-robot-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(path);
  return path;
}

std::optional<ChildProcess> ChildProcess::Start(const std::vector<std::string>& argv,
                                                const std::vector<std::string>& environment) {
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
  for (const std::string& entry : environment) env_strings.push_back(entry);
  std::vector<char*> args, env;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  for (const std::string& e : env_strings) env.push_back(const_cast<char*>(e.c_str()));
  env.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return std::nullopt;
  if (pid == 0) {
    ::execve(args[0], args.data(), env.data());
    ::_exit(127);
  }
  return ChildProcess(pid);
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept : pid_(other.pid_) { other.pid_ = -1; }

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    Kill();
    pid_ = std::exchange(other.pid_, -1);
  }
  return *this;
}

ChildProcess::~ChildProcess() { Kill(); }

void ChildProcess::Kill() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
}

void ChildProcess::Signal(int signal) const {
  if (pid_ > 0) ::kill(pid_, signal);
}

std::optional<int> ChildProcess::Wait(double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (pid_ > 0) {
    int status = 0;
    const pid_t done = ::waitpid(pid_, &status, WNOHANG);
    if (done == pid_) {
      pid_ = -1;
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return std::nullopt;
}

std::optional<int> RunCommand(const std::vector<std::string>& argv, double timeout_s) {
  std::optional<ChildProcess> child = ChildProcess::Start(argv);
  if (!child) return std::nullopt;
  return child->Wait(timeout_s);
}

std::vector<LoggedStep> ReadLog(const std::filesystem::path& path) {
  std::vector<LoggedStep> steps;
  std::ifstream file(path);
  for (std::string line; std::getline(file, line);) {
    if (line.empty()) continue;
    const nlohmann::json json = nlohmann::json::parse(line);
    LoggedStep step;
    step.step = json["step"].get<std::int64_t>();
    step.time_s = json["time_s"].get<double>();
    step.state = json["state"].get<std::string>();
    step.w = json["w"].get<double>();
    step.R_initial_camera = Rows(json["R"]);
    step.t_initial_camera = Vector3(json["t"]);
    step.linear_mps = Vector3(json["twist"]["linear_mps"]);
    step.angular_radps = Vector3(json["twist"]["angular_radps"]);
    for (const nlohmann::json& pixel : json["pixels"])
      step.pixels.push_back(pixel.is_null()
                                ? std::nullopt
                                : std::optional<Eigen::Vector2d>({pixel[0].get<double>(), pixel[1].get<double>()}));
    if (json.contains("kinematics")) {
      step.kinematic_R = Rows(json["kinematics"]["R"]);
      step.kinematic_t = Vector3(json["kinematics"]["t"]);
    }
    step.revision = json.value("revision", 0);
    if (json.contains("disturbance_time_s")) step.disturbance_time_s = json["disturbance_time_s"].get<double>();
    if (json.contains("target_offset_m")) step.target_offset_m = Vector3(json["target_offset_m"]);
    steps.push_back(std::move(step));
  }
  return steps;
}

Judgement JudgeLog(const api::Scenario& scenario, const std::vector<LoggedStep>& steps) {
  const SyntheticScene& scene = scenario.scene;
  const UnifiedCamera camera(scene.camera_true);
  Judgement judgement;
  judgement.steps = static_cast<int>(steps.size());
  judgement.image_tolerance_px = 1.0 + 2.0 * NoiseMagnitude(scene);
  judgement.displacement_m = scene.t_initial_desired_m.norm();
  std::vector<Obstacle> obstacles;
  if (scenario.constraints && scenario.constraints->obstacles)
    for (const auto& o : *scenario.constraints->obstacles) obstacles.push_back({o.center_m, o.safe_distance_m});
  // A drifting target (--target-drift) has moved its points, and with them
  // the desired camera, by the step's target_offset_m.
  const auto offset = [](const LoggedStep& step) { return step.target_offset_m.value_or(Eigen::Vector3d::Zero()); };
  for (const LoggedStep& step : steps) {
    judgement.farthest_m = std::max(judgement.farthest_m, step.t_initial_camera.norm());
    for (const Eigen::Vector3d& p : scene.points_initial_m) {
      if (InImage(camera, step.R_initial_camera.transpose() * (p + offset(step) - step.t_initial_camera))) continue;
      if (judgement.every_feature_in_image)
        judgement.first_violation = "feature out at t=" + std::to_string(step.time_s);
      judgement.every_feature_in_image = false;
    }
    for (const Obstacle& o : obstacles) {
      if ((step.t_initial_camera - o.center_initial_m).norm() >= o.safe_distance_m) continue;
      if (judgement.obstacles_clear) judgement.first_violation = "obstacle at t=" + std::to_string(step.time_s);
      judgement.obstacles_clear = false;
    }
  }
  if (steps.empty()) return judgement;
  const LoggedStep& last = steps.back();
  judgement.final_R = last.R_initial_camera;
  judgement.final_t = last.t_initial_camera;
  double squared = 0.0;
  const Eigen::Vector3d last_offset = offset(last);
  for (const Eigen::Vector3d& p : scene.points_initial_m) {
    const auto reached = camera.Project(last.R_initial_camera.transpose() * (p + last_offset - last.t_initial_camera));
    const auto desired = camera.Project(scene.R_initial_desired.transpose() * (p - scene.t_initial_desired_m));
    squared += reached && desired ? (*reached - *desired).squaredNorm() : 1e6;
  }
  judgement.final_image_error_px = std::sqrt(squared / static_cast<double>(scene.points_initial_m.size()));
  judgement.rotation_error_deg = RotationErrorDeg(last.R_initial_camera, scene.R_initial_desired);
  judgement.translation_error_m = (last.t_initial_camera - scene.t_initial_desired_m - last_offset).norm();
  return judgement;
}

NoiseLimitedPose BestPoseForDesiredPixels(const api::Scenario& scenario, const api::PlanRequest& request) {
  const SyntheticScene& scene = scenario.scene;
  const UnifiedCamera camera(scene.camera_true);
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector2d> observed;
  for (std::size_t j = 0; j < scene.points_initial_m.size(); ++j) {
    const std::optional<Eigen::Vector2d> m = camera.LiftToVirtualPlane(request.problem.pixels_desired[j]);
    if (!m) continue;
    points.push_back(scene.points_initial_m[j]);
    observed.push_back(*m);
  }
  const MotionPose truth{scene.R_initial_desired, scene.t_initial_desired_m};
  PoseRefinementOptions options;
  options.estimate_translation = scene.t_initial_desired_m.norm() > 0.0;
  options.max_iterations = 50;
  const std::optional<PoseRefinement> best = RefineCameraPose(points, observed, truth, options);
  const MotionPose pose = best ? best->pose : truth;
  return {pose.R_initial_camera, pose.t_initial_camera};
}

}  // namespace vsplan::robot_test
