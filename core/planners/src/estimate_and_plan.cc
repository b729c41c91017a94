#include "vsplan/core/planners/estimate_and_plan.h"

#include <algorithm>
#include <vector>

#include "elapsed_time.h"
#include "vsplan/core/planners/plan_camera_motion.h"

namespace vsplan {

namespace {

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
  Result<RelativePoseEstimate> estimate = EstimateRelativePose(problem, estimation_options);
  if (!estimate) return estimate.error();
  PlanningRun run;
  run.estimation_ms = MillisecondsSince(start);
  run.estimate = std::move(estimate).value();
  run.scene = MakePlanningScene(problem, run.estimate);
  run.constraints = constraints;
  run.options = options;
  Result<Plan> plan = PlanCameraMotion(run.scene, constraints, options);
  if (!plan) return plan.error();
  run.plan = std::move(plan).value();
  // A certificate for one of several poses the data allow is no promise about
  // the world: the plan says so instead.
  if (run.estimate.ambiguous) run.plan.status = PlanStatus::kAmbiguous;
  return run;
}

}  // namespace vsplan
