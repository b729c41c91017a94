#include "vsplan/core/planning_scene.h"

#include <algorithm>
#include <cmath>
#include <string>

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

Error InvalidConstraint(const std::string& message) { return {ErrorCode::kInvalidConstraint, message}; }

bool IsNonNegative(double value) { return std::isfinite(value) && value >= 0.0; }

std::optional<Error> ValidateValues(const PlanningScene& scene, const PlanConstraints& c) {
  const CameraIntrinsics& k = scene.camera.intrinsics();
  if (!IsNonNegative(c.image_margin_px) || 2.0 * c.image_margin_px >= std::min(k.width, k.height) - 1.0)
    return InvalidConstraint("image_margin_px must be >= 0 and leave some of the image: " +
                             std::to_string(c.image_margin_px));
  if (c.min_depth_m && !IsNonNegative(*c.min_depth_m))
    return InvalidConstraint("min_depth_m must be a finite number >= 0");
  for (size_t i = 0; i < c.obstacles.size(); ++i) {
    const Obstacle& o = c.obstacles[i];
    if (!o.center_initial_m.allFinite() || !(std::isfinite(o.safe_distance_m) && o.safe_distance_m > 0.0))
      return InvalidConstraint("obstacles[" + std::to_string(i) + "] needs a finite center and safe distance > 0");
  }
  for (size_t i = 0; i < c.workspace.size(); ++i) {
    const WorkspaceHalfSpace& h = c.workspace[i];
    if (!h.normal_initial.allFinite() || h.normal_initial.norm() == 0.0 || !std::isfinite(h.offset_m))
      return InvalidConstraint("workspace[" + std::to_string(i) + "] needs a finite nonzero normal and offset");
  }
  for (const auto& [name, speed] : {std::pair{"max_linear_speed_mps", c.max_linear_speed_mps},
                                    std::pair{"max_angular_speed_radps", c.max_angular_speed_radps}}) {
    if (speed && !(std::isfinite(*speed) && *speed > 0.0))
      return InvalidConstraint(std::string(name) + " must be a finite number > 0");
  }
  return std::nullopt;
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

std::optional<Error> ValidatePlanConstraints(const PlanningScene& scene, const PlanConstraints& constraints) {
  if (std::optional<Error> error = ValidateValues(scene, constraints)) return error;
  if (scene.metric) return std::nullopt;
  const char* needs_metric = !constraints.obstacles.empty()   ? "obstacles"
                             : !constraints.workspace.empty() ? "workspace"
                             : constraints.min_depth_m        ? "min_depth_m"
                                                              : nullptr;
  if (needs_metric == nullptr) return std::nullopt;
  return Error{ErrorCode::kScaleRequired,
               std::string(needs_metric) + " needs metric translation: " +
                   (scene.bearing_only ? "the views differ by a pure rotation, so the translation is zero and no "
                                         "depth is known"
                                       : "give target_model or scale.distance_m (the essential matrix fixes the "
                                         "translation only up to scale)")};
}

}  // namespace vsplan
