#include "vsplan/core/estimation/pose_estimation.h"

#include "estimation_steps.h"

namespace vsplan {

const char* EstimationMethodName(EstimationMethod method) {
  switch (method) {
    case EstimationMethod::kEssential:
      return "essential";
    case EstimationMethod::kHomography:
      return "homography";
    case EstimationMethod::kPureRotation:
      return "pure_rotation";
    case EstimationMethod::kPnp:
      return "pnp";
  }
  return "unknown";
}

Result<RelativePoseEstimate> EstimateRelativePose(const EstimationProblem& problem, const EstimationOptions& options) {
  if (auto error = ValidateEstimationProblem(problem)) return *error;
  const UnifiedCamera camera(problem.camera);
  if (problem.target_model_desired_m) return EstimateFromTargetModel(camera, problem, options);
  return EstimateFromTwoViews(camera, problem, options);
}

}  // namespace vsplan
