#pragma once
// Estimation, planning and certification in one call (what `vsplan plan` and
// the service run for a request): EstimateRelativePose, MakePlanningScene,
// then PlanCameraMotion.
//
// Thread-safety: as planner.h.

#include "vsplan/core/plan.h"
#include "vsplan/core/planning_scene.h"
#include "vsplan/core/pose_estimation.h"
#include "vsplan/core/result.h"

namespace vsplan {

struct PlanningRun {
  RelativePoseEstimate estimate;
  PlanningScene scene;
  PlanConstraints constraints;  // as planned
  PlannerOptions options;       // as planned
  Plan plan;
  double estimation_ms = 0.0;
};

Result<PlanningRun> EstimateAndPlan(const EstimationProblem& problem, const PlanConstraints& constraints,
                                    const PlannerOptions& options, const EstimationOptions& estimation_options = {});

}  // namespace vsplan
