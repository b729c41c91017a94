#include "vsplan/api/plan_conversion.h"

namespace vsplan::api {

PlanConstraints ToPlanConstraints(const std::optional<PlanConstraintsSpec>& spec) {
  PlanConstraints constraints;
  if (!spec) return constraints;
  constraints.image_margin_px = spec->image_margin_px.value_or(0.0);
  constraints.min_depth_m = spec->min_depth_m;
  for (const ObstacleSpec& o : spec->obstacles.value_or(std::vector<ObstacleSpec>{}))
    constraints.obstacles.push_back({o.center_m, o.safe_distance_m});
  for (const WorkspaceHalfSpaceSpec& h : spec->workspace.value_or(std::vector<WorkspaceHalfSpaceSpec>{})) {
    // Core keeps unit normals (plan_constraints.h): normal . t >= offset is
    // the same half-space as (normal / |n|) . t >= offset / |n|. The stable
    // norm does not overflow for a normal of 1e200 nor vanish for 1e-200.
    const double norm = h.normal.stableNorm();
    constraints.workspace.push_back({h.normal / norm, h.offset_m / norm});
  }
  constraints.max_linear_speed_mps = spec->max_linear_speed_mps;
  constraints.max_angular_speed_radps = spec->max_angular_speed_radps;
  return constraints;
}

PlannerOptions ToPlannerOptions(const std::optional<PlannerSpec>& spec) {
  PlannerOptions options;
  if (!spec) return options;
  options.method = spec->method.value_or(options.method);
  options.rotation_degree = spec->rotation_degree.value_or(options.rotation_degree);
  options.translation_degree = spec->translation_degree.value_or(options.translation_degree);
  options.objective = spec->objective.value_or(options.objective);
  options.time_limit_ms = spec->time_limit_ms.value_or(options.time_limit_ms);
  options.sample_period_s = spec->sample_period_s.value_or(options.sample_period_s);
  options.horizon_steps = spec->horizon_steps.value_or(options.horizon_steps);
  return options;
}

}  // namespace vsplan::api
