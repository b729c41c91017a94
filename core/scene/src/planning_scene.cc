#include "vsplan/core/scene/planning_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace vsplan {

namespace {

// invalid_constraint at /constraints/<field>; the message starts with the field.
Error InvalidConstraint(const std::string& field, const std::string& rule) {
  return {ErrorCode::kInvalidConstraint, field + " " + rule, "/constraints/" + field};
}

bool IsNonNegative(double value) { return std::isfinite(value) && value >= 0.0; }

bool IsPlannableLength(double value_m) { return std::isfinite(value_m) && std::abs(value_m) <= kMaxMetricLengthM; }

std::string LengthRule() {
  char rule[64];
  std::snprintf(rule, sizeof rule, "must be a finite number of metres of magnitude <= %g", kMaxMetricLengthM);
  return rule;
}

std::optional<Error> ValidateValues(const PlanningScene& scene, const PlanConstraints& c) {
  const CameraIntrinsics& k = scene.camera.intrinsics();
  if (!IsNonNegative(c.image_margin_px) || 2.0 * c.image_margin_px >= std::min(k.width, k.height) - 1.0)
    return InvalidConstraint("image_margin_px",
                             "must be >= 0 and leave some of the image: " + std::to_string(c.image_margin_px));
  if (c.min_depth_m && !(IsNonNegative(*c.min_depth_m) && IsPlannableLength(*c.min_depth_m)))
    return InvalidConstraint("min_depth_m", "must be >= 0 and " + LengthRule());
  for (size_t i = 0; i < c.obstacles.size(); ++i) {
    const Obstacle& o = c.obstacles[i];
    const std::string field = "obstacles/" + std::to_string(i);
    for (int k = 0; k < 3; ++k) {
      if (!IsPlannableLength(o.center_initial_m[k]))
        return InvalidConstraint(field + "/center_m/" + std::to_string(k), LengthRule());
    }
    if (!(o.safe_distance_m > 0.0 && IsPlannableLength(o.safe_distance_m)))
      return InvalidConstraint(field + "/safe_distance_m", "must be > 0 and " + LengthRule());
  }
  for (size_t i = 0; i < c.workspace.size(); ++i) {
    const WorkspaceHalfSpace& h = c.workspace[i];
    const std::string field = "workspace/" + std::to_string(i);
    if (!h.normal_initial.allFinite() || h.normal_initial.norm() == 0.0)
      return InvalidConstraint(field + "/normal", "needs a finite nonzero normal");
    if (!IsPlannableLength(h.offset_m / h.normal_initial.norm()))
      return InvalidConstraint(field + "/offset_m", "divided by |normal| " + LengthRule());
  }
  for (const auto& [name, speed] : {std::pair{"max_linear_speed_mps", c.max_linear_speed_mps},
                                    std::pair{"max_angular_speed_radps", c.max_angular_speed_radps}}) {
    if (speed && !(std::isfinite(*speed) && *speed > 0.0))
      return InvalidConstraint(name, "must be a finite number > 0");
  }
  return std::nullopt;
}

// A metric translation comes from scale.distance_m or from the target
// model; the api decoder bounds both with their fields, so this guards the
// core API and names the scale, the common source. Points are not bounded:
// a feature near infinity (no parallax) is triangulated far away in any
// scene.
std::optional<Error> ValidateSceneExtent(const PlanningScene& scene) {
  if (!scene.metric || IsPlannableLength(scene.t_initial_desired.norm())) return std::nullopt;
  return Error{ErrorCode::kInvalidScale,
               "the metric translation between the cameras " + LengthRule() +
                   "; give scale.distance_m or target_model in metres",
               "/scale/distance_m"};
}

}  // namespace

std::optional<Error> ValidatePlanConstraints(const PlanningScene& scene, const PlanConstraints& constraints) {
  if (std::optional<Error> error = ValidateSceneExtent(scene)) return error;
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
                                         "translation only up to scale)"),
               std::string("/constraints/") + needs_metric};
}

}  // namespace vsplan
