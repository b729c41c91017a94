#include "vsplan/core/plan_pipeline.h"

#include <chrono>

#include "vsplan/core/planner.h"

namespace vsplan {

Result<PlanningRun> EstimateAndPlan(const EstimationProblem& problem, const PlanConstraints& constraints,
                                    const PlannerOptions& options, const EstimationOptions& estimation_options) {
  const auto start = std::chrono::steady_clock::now();
  Result<RelativePoseEstimate> estimate = EstimateRelativePose(problem, estimation_options);
  if (!estimate) return estimate.error();
  PlanningRun run;
  run.estimation_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  run.estimate = std::move(estimate).value();
  run.scene = MakePlanningScene(problem, run.estimate);
  run.constraints = constraints;
  run.options = options;
  Result<Plan> plan = PlanCameraMotion(run.scene, constraints, options);
  if (!plan) return plan.error();
  run.plan = std::move(plan).value();
  return run;
}

}  // namespace vsplan
