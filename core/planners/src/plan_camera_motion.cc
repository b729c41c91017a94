#include "vsplan/core/planners/plan_camera_motion.h"

#include <cmath>
#include <string>

#include "maxmin_planner.h"
#include "pbvs_planner.h"
#include "sos_planner.h"

namespace vsplan {

namespace {

// invalid_planner_options at /planner/<field>; the message starts with the field.
Error InvalidOption(const std::string& field, const std::string& rule) {
  return {ErrorCode::kInvalidPlannerOptions, field + " " + rule, "/planner/" + field};
}

bool IsPositive(double value) { return std::isfinite(value) && value > 0.0; }

}  // namespace

std::optional<Error> ValidatePlannerOptions(const PlannerOptions& options) {
  for (const auto& [name, degree] : {std::pair{"rotation_degree", options.rotation_degree},
                                     std::pair{"translation_degree", options.translation_degree}}) {
    if (degree < 1 || degree > kMaxPathDegree)
      return InvalidOption(name, "must be in 1.." + std::to_string(kMaxPathDegree) + ", got " + std::to_string(degree));
  }
  if (!IsPositive(options.time_limit_ms)) return InvalidOption("time_limit_ms", "must be a finite number > 0");
  if (!(options.sample_period_s >= kMinSamplePeriodS && options.sample_period_s <= kMaxSamplePeriodS))
    return InvalidOption("sample_period_s", "must be in [" + std::to_string(kMinSamplePeriodS) + ", " +
                                                std::to_string(kMaxSamplePeriodS) + "] s");
  if (options.horizon_steps < 1 || options.horizon_steps > kMaxHorizonSteps)
    return InvalidOption("horizon_steps", "must be in 1.." + std::to_string(kMaxHorizonSteps) + ", got " +
                                              std::to_string(options.horizon_steps));
  return std::nullopt;
}

std::optional<Error> ValidatePlanningInput(const PlanningScene& scene, const PlanConstraints& constraints,
                                           const PlannerOptions& options) {
  if (std::optional<Error> error = ValidatePlanConstraints(scene, constraints)) return error;
  if (std::optional<Error> error = ValidatePlannerOptions(options)) return error;
  switch (options.method) {
    case PlannerMethod::kMaxMin:
      return std::nullopt;
    case PlannerMethod::kSos:
      return SosApplicability(scene);
    case PlannerMethod::kPbvs:
      return PbvsApplicability(scene);
  }
  return Error{ErrorCode::kInvalidPlannerOptions, "unknown planner method", "/planner/method"};
}

Result<Plan> PlanCameraMotion(const PlanningScene& scene, const PlanConstraints& constraints,
                              const PlannerOptions& options) {
  if (std::optional<Error> error = ValidatePlanningInput(scene, constraints, options)) return *error;
  switch (options.method) {
    case PlannerMethod::kMaxMin:
      return PlanMaxMin(scene, constraints, options);
    case PlannerMethod::kSos:
      return PlanSos(scene, constraints, options);
    case PlannerMethod::kPbvs:
      return PlanPbvs(scene, constraints, options);
  }
  return Error{ErrorCode::kInvalidPlannerOptions, "unknown planner method", "/planner/method"};
}

}  // namespace vsplan
