#pragma once
// The PBVS planner of Wang–Thunberg–Hu ("A transformation of the position
// based visual servoing problem into a convex optimization problem", CDC
// 2012): a sampled camera motion with the camera-frame twist held on every
// step of Ts (sampled_motion.h), planned in two convex steps (the rotation
// about the fixed axis of the remaining rotation at a rate from Wang (19),
// then the translation by a banded QP, Wang (20)–(25)), re-planned over a
// receding horizon (Wang Algorithm 1), and certified for every instant, not
// only at the samples (motion_certificate.h). How, and where the paper is
// loose (the sign in (10), the cost (7), the occlusion condition (16)):
// docs/planners.md, "pbvs".
//
// Scope: a metric pose and a pinhole camera (PbvsApplicability).
//
// Thread-safety: pure functions with no global state and no lock (the QP
// solver is part of core); safe to call concurrently. Deterministic.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "motion_certificate.h"
#include "vsplan/core/base/result.h"
#include "vsplan/core/certify/constraint_atoms.h"
#include "vsplan/core/certify/path_certificate.h"
#include "vsplan/core/path/sampled_motion.h"
#include "vsplan/core/planners/plan.h"
#include "vsplan/core/scene/plan_constraints.h"
#include "vsplan/core/scene/planning_scene.h"

namespace vsplan {

inline constexpr double kPbvsImageTighteningPx = 0.25;
inline constexpr double kPbvsRelativeTightening = 1e-3;
inline constexpr int kPbvsMaxExchangeRounds = 6;

// method_unsupported (at /planner/method) without a metric pose, for a pure
// rotation, or for a non-pinhole lens.
std::optional<Error> PbvsApplicability(const PlanningScene& scene);

// Plans from the initial camera (identity, origin) to the desired pose.
// Precondition: ValidatePlanningInput (plan_camera_motion.h) passed. Outcomes: kCertified when the
// certificate holds, the speed bounds hold and the rotation completes;
// kInfeasible otherwise (certificate.binding names the constraint);
// kSolverFailed with the QP status when it did not converge and the result
// is not certified; kTimeLimit when options.time_limit_ms ran out.
Result<Plan> PlanPbvs(const PlanningScene& scene, const PlanConstraints& constraints, const PlannerOptions& options);

// Receding horizon (Wang Algorithm 1): plans from the measured camera pose
// T_initial_camera (in the scene's initial frame) to the desired pose, over a
// new horizon of options.horizon_steps; the image correction of Chesi (28)
// is blended over the new horizon (w = time / (N Ts)). With PBVS feedback
// the measurement is the camera relative to the target, T_desired_camera;
// pass R_initial_desired T_desired_camera so that the plan drives the
// measured error to zero. Precondition (checked): a finite pose with R
// orthonormal to 1e-6; ValidatePlanningInput passed. Outcomes as PlanPbvs.
Result<Plan> PlanPbvsFrom(const PlanningScene& scene, const PlanConstraints& constraints, const PlannerOptions& options,
                          const Eigen::Matrix3d& R_initial_camera, const Eigen::Vector3d& t_initial_camera);

// The plane-side condition that replaces Wang (16) when the features are
// coplanar (RMS distance to their best-fit plane <= 1e-3 of their spread):
// the half-space n^T t >= max_i n^T h_i with the unit normal n pointing to
// the initial camera. nullopt for a non-planar target or when the initial
// camera lies in the plane.
std::optional<WorkspaceHalfSpace> TargetPlaneHalfSpace(const PlanningScene& scene);

// The atoms the planner certifies: BuildConstraintAtoms on the constraints
// plus TargetPlaneHalfSpace as the last workspace half-space, if any.
std::vector<ConstraintAtom> PbvsConstraintAtoms(const PlanningScene& scene, const PlanConstraints& constraints);

}  // namespace vsplan
