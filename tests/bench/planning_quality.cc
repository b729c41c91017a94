// Planning quality on a seeded random set of hard scenes: the
// fraction certified per planner and per degree, the median margin and time,
// the straight line as the baseline, and how often the plan also holds on the
// true scene. Writes a Markdown table to stdout.
//
//   vsplan_planning_quality [SCENES=200] [SEED=1]
//
// Scenes are generated like the public ones (GenerateRandomScene: look-at
// motions, pinhole and unified lenses, noise and calibration error, metric
// scale from the camera distance), with a 5 px image margin and, for 60 % of
// them, a sphere placed across the straight path (the rest break visibility or
// depth by themselves); only scenes whose true straight line breaks a
// constraint are kept. "Admitted by the truth": the
// max–min planner with sigma, tau in {2, 3}, run on the true scene (true
// camera, pose and points, exact pixels), finds a certified path.

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "pbvs_planner.h"
#include "vsplan/core/certify/constraint_atoms.h"
#include "vsplan/core/certify/path_certificate.h"
#include "vsplan/core/planners/estimate_and_plan.h"
#include "vsplan/core/planners/plan_camera_motion.h"
#include "vsplan/core/sim/synthetic_scene.h"

namespace vsplan {
namespace {

constexpr double kImageMarginPx = 5.0;

struct HardScene {
  SyntheticScene truth;
  EstimationProblem problem;
  PlanConstraints constraints;
  PlanningScene true_scene;
  bool admitted = false;
};

// The scene a planner would get from a perfect estimate: the true camera,
// pose and points, and the exact pixels (so Chesi's corrections are zero).
PlanningScene TrueScene(const SyntheticScene& s) {
  const UnifiedCamera camera(s.camera_true);
  EstimationProblem exact;
  exact.camera = s.camera_true;
  RelativePoseEstimate truth;
  truth.method = EstimationMethod::kPnp;
  truth.R_initial_desired = s.R_initial_desired;
  truth.t_initial_desired = s.t_initial_desired_m;
  truth.metric = true;
  truth.points_initial = s.points_initial_m;
  truth.inliers.assign(s.points_initial_m.size(), true);
  truth.num_inliers = static_cast<int>(s.points_initial_m.size());
  for (const Eigen::Vector3d& h : s.points_initial_m) {
    exact.pixels_initial.push_back(*camera.Project(h));
    exact.pixels_desired.push_back(*camera.Project(s.R_initial_desired.transpose() * (h - s.t_initial_desired_m)));
  }
  return MakePlanningScene(exact, truth);
}

// A sphere across the straight path, clear of both ends.
std::optional<Obstacle> ObstacleAcross(const Eigen::Vector3d& t_end, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double length = t_end.norm();
  const double radius = (0.25 + 0.2 * unit(rng)) * length;
  Eigen::Vector3d side = t_end.unitOrthogonal();
  side = Eigen::AngleAxisd(2 * M_PI * unit(rng), t_end.normalized()) * side;
  const Eigen::Vector3d center = (0.35 + 0.3 * unit(rng)) * t_end + 0.5 * radius * unit(rng) * side;
  if (center.norm() < 1.15 * radius || (t_end - center).norm() < 1.15 * radius) return std::nullopt;
  return Obstacle{center, radius};
}

bool StraightLineBreaks(const PlanningScene& truth, const PlanConstraints& constraints) {
  const CameraPath line(truth.R_initial_desired, truth.t_initial_desired, 1, 1);
  return !CertifyPath(line, truth, BuildConstraintAtoms(truth, constraints)).certified;
}

bool AdmittedByTruth(const PlanningScene& truth, const PlanConstraints& constraints) {
  for (int degree : {2, 3}) {
    PlannerOptions options;
    options.rotation_degree = options.translation_degree = degree;
    const Result<Plan> plan = PlanCameraMotion(truth, constraints, options);
    if (plan.ok() && plan->status == PlanStatus::kCertified) return true;
  }
  return false;
}

std::vector<HardScene> GenerateHardScenes(int count, std::uint64_t seed) {
  RandomSceneOptions options;
  options.min_points = 6;
  options.max_points = 16;
  options.planar_probability = 0.2;
  options.max_noise_px = 1.0;
  options.max_focal_error = 0.03;
  options.min_baseline_ratio = 0.3;
  options.max_baseline_ratio = 0.9;
  std::mt19937_64 rng(seed);
  std::vector<HardScene> scenes;
  // At most 60 % of the set with an obstacle; the rest are scenes whose
  // straight line breaks visibility or depth by itself (rarer).
  const int max_with_obstacle = (3 * count) / 5;
  int with_obstacle = 0;
  for (std::uint64_t attempt = 0; static_cast<int>(scenes.size()) < count && attempt < 200000; ++attempt) {
    HardScene hard;
    hard.truth = GenerateRandomScene(seed * 1000003 + attempt, options);
    if (!hard.truth.camera_distance_m) continue;
    hard.constraints.image_margin_px = kImageMarginPx;
    if (with_obstacle < max_with_obstacle) {
      const std::optional<Obstacle> obstacle = ObstacleAcross(hard.truth.t_initial_desired_m, rng);
      if (obstacle) hard.constraints.obstacles.push_back(*obstacle);
    }
    const Result<EstimationProblem> problem = RenderEstimationProblem(hard.truth);
    if (!problem.ok()) continue;
    hard.problem = problem.value();
    hard.true_scene = TrueScene(hard.truth);
    if (ValidatePlanConstraints(hard.true_scene, hard.constraints)) continue;
    if (!StraightLineBreaks(hard.true_scene, hard.constraints)) continue;
    hard.admitted = AdmittedByTruth(hard.true_scene, hard.constraints);
    with_obstacle += !hard.constraints.obstacles.empty();
    scenes.push_back(std::move(hard));
  }
  return scenes;
}

struct Configuration {
  std::string name;
  PlannerOptions options;
  bool straight_line = false;  // baseline: certify the straight line only
};

struct Tally {
  int applicable = 0;
  int certified = 0;
  int admitted = 0;
  int certified_admitted = 0;
  int holds_on_truth = 0;
  std::vector<double> slack, time_ms, iterations;
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The planned path checked on the true scene: the true points through the
// true camera, the path in the (metric) initial frame.
bool HoldsOnTruth(const Plan& plan, const HardScene& hard) {
  const std::vector<ConstraintAtom> atoms = BuildConstraintAtoms(hard.true_scene, hard.constraints);
  if (plan.motion) return CertifySampledMotion(*plan.motion, hard.true_scene, atoms).certified;
  return plan.path && CertifyPath(*plan.path, hard.true_scene, atoms).certified;
}

void Evaluate(const Configuration& configuration, const HardScene& hard, Tally* tally) {
  const auto start = std::chrono::steady_clock::now();
  Result<PlanningRun> run = [&]() -> Result<PlanningRun> {
    if (!configuration.straight_line) return EstimateAndPlan(hard.problem, hard.constraints, configuration.options);
    Result<RelativePoseEstimate> estimate = EstimateRelativePose(hard.problem);
    if (!estimate.ok()) return estimate.error();
    PlanningRun r;
    r.estimate = estimate.value();
    r.scene = MakePlanningScene(hard.problem, r.estimate);
    r.plan.path = CameraPath(r.scene.R_initial_desired, r.scene.t_initial_desired, 1, 1);
    r.plan.certificate = CertifyPath(*r.plan.path, r.scene, BuildConstraintAtoms(r.scene, hard.constraints));
    r.plan.status = r.plan.certificate.certified ? PlanStatus::kCertified : PlanStatus::kInfeasible;
    return r;
  }();
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!run.ok() && run.error().code == ErrorCode::kMethodUnsupported) return;  // not applicable
  ++tally->applicable;
  tally->admitted += hard.admitted;
  if (!run.ok()) return;
  const Plan& plan = run->plan;
  const bool certified = plan.status == PlanStatus::kCertified;
  tally->certified += certified;
  tally->certified_admitted += certified && hard.admitted;
  tally->holds_on_truth += certified && HoldsOnTruth(plan, hard);
  tally->slack.push_back(plan.certificate.smallest_slack());
  tally->time_ms.push_back(ms);
  tally->iterations.push_back(plan.solver.iterations);
}

std::vector<Configuration> Configurations() {
  std::vector<Configuration> configurations;
  configurations.push_back({"straight line (baseline)", PlannerOptions{}, true});
  for (int sigma = 1; sigma <= 3; ++sigma) {
    for (int tau = 1; tau <= 3; ++tau) {
      PlannerOptions options;
      options.rotation_degree = sigma;
      options.translation_degree = tau;
      configurations.push_back({"maxmin σ=" + std::to_string(sigma) + " τ=" + std::to_string(tau), options});
    }
  }
  for (int tau = 1; tau <= 3; ++tau) {
    PlannerOptions options;
    options.method = PlannerMethod::kSos;
    options.rotation_degree = 1;
    options.translation_degree = tau;
    configurations.push_back({"sos σ=1 τ=" + std::to_string(tau), options});
  }
  PlannerOptions pbvs;
  pbvs.method = PlannerMethod::kPbvs;
  configurations.push_back({"pbvs N=50 Ts=0.02", pbvs});
  return configurations;
}

}  // namespace
}  // namespace vsplan

int main(int argc, char** argv) {
  using namespace vsplan;
  const int count = argc > 1 ? std::atoi(argv[1]) : 200;
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const std::vector<HardScene> scenes = GenerateHardScenes(count, seed);
  int admitted = 0, with_obstacle = 0, unified = 0;
  for (const HardScene& s : scenes) {
    admitted += s.admitted;
    with_obstacle += !s.constraints.obstacles.empty();
    unified += s.truth.camera_true.xi > 0.0;
  }
  std::printf("%zu hard scenes (seed %llu): %d with an obstacle, %d unified-lens, %d admitted by the truth\n\n",
              scenes.size(), static_cast<unsigned long long>(seed), with_obstacle, unified, admitted);
  std::printf(
      "| planner | applicable | certified | certified / admitted | certified and holds on truth | median slack | "
      "median ms | median iterations |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const Configuration& configuration : Configurations()) {
    Tally tally;
    for (const HardScene& scene : scenes) Evaluate(configuration, scene, &tally);
    const auto percent = [](int a, int b) { return b == 0 ? 0.0 : 100.0 * a / b; };
    std::printf("| %s | %d | %.1f %% | %.1f %% (%d / %d) | %.1f %% | %.3f | %.1f | %.0f |\n",
                configuration.name.c_str(), tally.applicable, percent(tally.certified, tally.applicable),
                percent(tally.certified_admitted, tally.admitted), tally.certified_admitted, tally.admitted,
                percent(tally.holds_on_truth, tally.applicable), Median(tally.slack), Median(tally.time_ms),
                Median(tally.iterations));
    std::fflush(stdout);
  }
  return 0;
}
