#pragma once
// Estimation, planning and certification in one call (what `vsplan plan` and
// the service run for a request): EstimateRelativePose, MakePlanningScene,
// then PlanCameraMotion.
//
// Thread-safety: as plan_camera_motion.h.

#include "vsplan/core/base/result.h"
#include "vsplan/core/estimation/pose_estimation.h"
#include "vsplan/core/planners/plan.h"
#include "vsplan/core/scene/planning_scene.h"

namespace vsplan {

// The scene of an estimate. Only inliers are planned: an outlier's structure
// is not trusted (the estimate's `rejected` lists the others, and the plan
// reports them). The Chesi (28) corrections are the measured pixels minus the
// projections of the estimated points at both ends.
PlanningScene MakePlanningScene(const EstimationProblem& problem, const RelativePoseEstimate& estimate);

struct PlanningRun {
  RelativePoseEstimate estimate;
  PlanningScene scene;
  PlanConstraints constraints;  // as planned
  PlannerOptions options;       // as planned
  Plan plan;
  double estimation_ms = 0.0;
};

// The plan's status is kAmbiguous whenever the estimate is ambiguous,
// whatever the certificate of the chosen hypothesis says.
Result<PlanningRun> EstimateAndPlan(const EstimationProblem& problem, const PlanConstraints& constraints,
                                    const PlannerOptions& options, const EstimationOptions& estimation_options = {});

}  // namespace vsplan
