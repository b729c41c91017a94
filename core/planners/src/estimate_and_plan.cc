#include "vsplan/core/planners/estimate_and_plan.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "elapsed_time.h"
#include "vsplan/core/planners/plan_camera_motion.h"

namespace vsplan {

namespace {

// Longer budgets are treated as unbounded (a deadline this far ahead is
// never reached, and no time_point arithmetic overflows).
constexpr double kMaxTimeLimitMs = 1e12;

double Median(std::vector<double> values) {
  if (values.empty()) return 1.0;
  const auto middle = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

Eigen::Vector2d ProjectionResidual(const UnifiedCamera& camera, const Eigen::Vector2d& measured,
                                   const Eigen::Vector3d& p_camera) {
  const std::optional<Eigen::Vector2d> projected = camera.Project(p_camera);
  return projected ? Eigen::Vector2d(measured - *projected) : Eigen::Vector2d::Zero();
}

}  // namespace

PlanningScene MakePlanningScene(const EstimationProblem& problem, const RelativePoseEstimate& estimate) {
  PlanningScene scene;
  scene.camera = UnifiedCamera(problem.camera);
  scene.R_initial_desired = estimate.R_initial_desired;
  scene.bearing_only = !estimate.has_depth;
  scene.metric = estimate.metric && estimate.has_depth;
  scene.t_initial_desired = scene.bearing_only ? Eigen::Vector3d::Zero() : estimate.t_initial_desired;
  std::vector<double> depths;
  for (size_t i = 0; i < estimate.points_initial.size(); ++i) {
    if (!estimate.inliers[i]) continue;
    const Eigen::Vector3d& h = estimate.points_initial[i];
    scene.points_initial.push_back(h);
    scene.pixels_initial.push_back(problem.pixels_initial[i]);
    scene.pixels_desired.push_back(problem.pixels_desired[i]);
    scene.correspondence_index.push_back(static_cast<int>(i));
    scene.pixel_correction_initial.push_back(ProjectionResidual(scene.camera, problem.pixels_initial[i], h));
    const Eigen::Vector3d h_desired = scene.R_initial_desired.transpose() * (h - scene.t_initial_desired);
    scene.pixel_correction_desired.push_back(ProjectionResidual(scene.camera, problem.pixels_desired[i], h_desired));
    depths.push_back(h.z());
  }
  scene.depth_scale = scene.bearing_only ? 1.0 : std::max(Median(depths), 1e-9);
  return scene;
}

Result<PlanningRun> EstimateAndPlan(const EstimationProblem& problem, const PlanConstraints& constraints,
                                    const PlannerOptions& options, const EstimationOptions& estimation_options) {
  const SteadyClock::time_point start = SteadyClock::now();
  // time_limit_ms is the budget of the whole call: estimation stops at the
  // deadline (pose_estimation.h) and the planner gets what is left.
  const SteadyClock::time_point deadline =
      start + std::chrono::duration_cast<SteadyClock::duration>(
                  std::chrono::duration<double, std::milli>(std::min(options.time_limit_ms, kMaxTimeLimitMs)));
  EstimationOptions bounded = estimation_options;
  if (!bounded.deadline || *bounded.deadline > deadline) bounded.deadline = deadline;
  Result<RelativePoseEstimate> estimate = EstimateRelativePose(problem, bounded);
  const double estimation_ms = MillisecondsSince(start);
  if (!estimate) {
    Error error = estimate.error();
    if (SteadyClock::now() >= deadline && error.field.empty())
      error.message += " (estimation stopped at the time limit of " + std::to_string(options.time_limit_ms) + " ms)";
    return error;
  }
  PlanningRun run;
  run.estimation_ms = estimation_ms;
  run.estimate = std::move(estimate).value();
  run.scene = MakePlanningScene(problem, run.estimate);
  run.constraints = constraints;
  run.options = options;
  PlannerOptions planning = options;
  // A planner given (almost) nothing stops at its first check: time_limit.
  constexpr double kLeastPlanningMs = 1e-3;
  if (std::isfinite(options.time_limit_ms) && options.time_limit_ms > 0.0)
    planning.time_limit_ms = std::max(options.time_limit_ms - estimation_ms, kLeastPlanningMs);
  Result<Plan> plan = PlanCameraMotion(run.scene, constraints, planning);
  if (!plan) return plan.error();
  run.plan = std::move(plan).value();
  // A certificate for one of several poses the data allow is no promise about
  // the world: the plan says so instead.
  if (run.estimate.ambiguous) run.plan.status = PlanStatus::kAmbiguous;
  return run;
}

}  // namespace vsplan
