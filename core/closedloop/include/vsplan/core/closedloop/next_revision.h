#pragma once
// The next plan revision of an execution (docs/closed_loop.md): what the
// loop plans from everything it knows so far, as a pure function that a
// planning worker runs for the service.
//
//   No view yet, no belief: the request's two views alone
//     (EstimateRelativePose). An unambiguous estimate gives its plan
//     (MakePlanningScene, PlanCameraMotion), image tracking from the start;
//     an ambiguous one gives the probe (PlanProbe, probe_planner.h) under
//     every hypothesis' structure, followed by kinematics from the start.
//   Views with known motion (the probe's end, the current view of a
//     replan): the two-view hypotheses, or the belief so far, refined on
//     every view (EstimateWithKnownMotion, known_motion_estimation.h). When
//     the views separate the hypotheses (or refine the one belief), the
//     revision is planned from `start` — the camera where it will begin,
//     its view there and its velocity — on the refined structure as a metric
//     target model (TargetModelProblemInView, then the target-model path of
//     EstimateRelativePose: the pose of the current view on the structure),
//     the constraints re-expressed in that camera's frame
//     (ConstraintsInFrame), the velocity as the path's initial rate (a
//     moving start: max–min, degrees at least kMovingStart*Degree). When
//     they do not separate, probe_not_separating with the views' reason:
//     the loop never guesses — unless it may probe again (probes_left, at a
//     probe's end): then the next probe, from the last view, certified under
//     every minimum the views left (each refined hypothesis that stands for
//     its own minimum, in that camera's frame) and separating them most; its
//     end is refined on every view so far.
//
// Frames: `start` is the camera of the request's initial view; every pose
// here is T_start_* in metres; a revision's plan is in the frame of the
// camera it begins at (T_start_initial).
//
// Thread-safety: a pure function (the solvers inside serialize themselves).

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "vsplan/core/base/result.h"
#include "vsplan/core/closedloop/probe_planner.h"
#include "vsplan/core/estimation/known_motion_estimation.h"
#include "vsplan/core/estimation/pose_estimation.h"
#include "vsplan/core/planners/estimate_and_plan.h"
#include "vsplan/core/planners/plan.h"
#include "vsplan/core/scene/plan_constraints.h"

namespace vsplan {

// A view the robot made during the execution, with its pose from the
// robot's kinematics (metres) and their error.
struct LoopView {
  ViewPixels pixels;  // by correspondence index
  Eigen::Isometry3d T_start_view = Eigen::Isometry3d::Identity();
  KinematicSigma sigma;
};

// Where the next revision begins: the camera's pose there (from the
// kinematics, or predicted to the switch), what it sees there, and its
// velocity (camera frame; none: at rest).
struct RevisionStart {
  Eigen::Isometry3d T_start_camera = Eigen::Isometry3d::Identity();
  ViewPixels pixels;
  std::optional<InitialRate> velocity;
};

struct NextRevisionInput {
  EstimationProblem problem;    // the request: camera, the two views' pixels, scale, noise
  PlanConstraints constraints;  // in the start frame
  PlannerOptions planner;       // the request's
  ProbeOptions probe;           // pixel_sigma_px is the problem's noise
  std::vector<LoopView> views;  // oldest first
  // Absent with views: the last view, at rest (the end of a probe).
  std::optional<RevisionStart> start;
  // The estimate the loop resolved before (metric), refined from on the
  // views instead of the two-view hypotheses.
  std::optional<KnownMotionEstimate> belief;
  // At a probe's end (views, no belief): how many more probes the execution
  // allows when the views do not settle the estimate.
  int probes_left = 0;
};

enum class RevisionKind { kPlan, kProbe };
const char* RevisionKindName(RevisionKind kind);  // "plan", "probe"

struct NextRevision {
  RevisionKind kind = RevisionKind::kPlan;
  // kPlan: the plan in the frame of the camera it begins at (certified or
  // not: its status says). kProbe: the probe as a plan (method kProbe, its
  // path the probe's, the scene the chosen hypothesis', the certificate the
  // hypothesis' with the smallest slack; certified).
  PlanningRun run;
  Eigen::Isometry3d T_start_initial = Eigen::Isometry3d::Identity();
  std::optional<ProbePlan> probe;             // kProbe
  std::optional<KnownMotionEstimate> belief;  // refined on views (none from two views alone)
};

// A moving start is planned by max–min at kMovingStartRotationDegree /
// kMovingStartTranslationDegree at least (plan.h: the rate fixes the first
// coefficients), whatever method the request named: the other planners
// cannot start at a velocity.
Result<NextRevision> PlanNextRevision(const NextRevisionInput& input, const EstimationOptions& options = {});

}  // namespace vsplan
