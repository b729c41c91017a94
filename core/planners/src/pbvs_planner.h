#pragma once
// The PBVS planner of Wang–Thunberg–Hu ("A transformation of the position
// based visual servoing problem into a convex optimization problem", CDC
// 2012; "Wang" below): a sampled camera motion with the twist held on every
// step of Ts (pbvs_motion.h), planned in two convex steps and certified for
// every instant, not only at the samples.
//
// Step 1, rotation (Wang §IV-A). The camera turns about the fixed axis u of
// the remaining rotation R_start^T R_initial_desired = exp(theta [u]x), the
// geodesic of SO(3), with omega_c = k u on every step: Wang (19),
// omega_c = -k sign(theta) in his error coordinates, with a discrete end (the
// step that would cross theta = 0 runs at the reduced rate that lands on it).
// (19) rather than (18) (omega_c = -k theta): (18) decays exponentially and
// never reaches the desired orientation in finite time, so the terminal pose
// of the horizon could not be the desired one; it also spends the speed bound
// only at t0. The rate k is chosen in [theta / (N Ts), k_max], k_max =
// max_angular_speed_radps / |u|_inf (the per-axis bound (5), |k u_i| <= beta),
// in the order of Algorithm 1 step 4 ("if infeasible, solve theta again"):
//   1. k = theta / (N Ts): the slowest rate that completes at the end of the
//      horizon; rotation and translation progress together (the geodesic
//      analogue of Chesi's straight line), which keeps the features near the
//      interpolation of their initial and desired images;
//   2. k = k_max, then hold (only when a speed bound is given and faster).
// Without max_angular_speed_radps only 1 is tried. When even k_max cannot
// complete theta within N Ts, the plan rotates at k_max throughout, does not
// reach the desired orientation, and is reported kInfeasible with solver
// status "rotation_incomplete" (a receding-horizon caller re-plans).
//
// Step 2, translation (Wang §IV-B, (20)–(25)). With R(s) known in closed
// form, t(k+1) = t(k) + B(k) v(k) (22) with B(k) in closed form (23)
// (pbvs_motion.h). The QP (24)/(25) is solved in the positions
// x = (t_1, ..., t_{N-1}) (initial frame, metres): t_0 is the start and
// t_N = t_initial_desired exactly (the terminal condition, held bitwise),
// and v_k = B_k^-1 (t_{k+1} - t_k) (B_k is invertible for |omega| Ts < 2 pi).
// This is Wang's problem with the equalities (22) eliminated; it makes the
// cost's residuals and every constraint row banded (bandwidth 11), so a
// banded interior-point QP solves it in O(N) per iteration (src/qp_banded.h;
// the cost is kept as residual rows because cond(J^T J) reaches 1e12 at
// N = 300 with the jerk weight Ts^-6).
//   cost (25a): sum_k |v_k|^2 + sum_{i=1..3} sum_k |Delta^i t_k / Ts^i|^2,
//     the discrete velocity, acceleration and jerk of t_0..t_N. Wang's (7)
//     writes the norm of the *sum* of the derivatives, which mixes units and
//     lets them cancel; (24) and (25a) use the sum of the norms, used here.
//     With Ts = 0.02 s the weights Ts^-2i make the jerk term dominate: the
//     result is close to the minimum-jerk path that meets the constraints.
//   speed (6): |v_k,i| <= max_linear_speed_mps for each camera axis i — the
//     box of Wang (5), in the camera frame where the twist is held (exact
//     for the whole step, since v_k is constant on it). A Euclidean bound
//     |v_k| <= alpha would make the problem a SOCP; the box is Wang's choice
//     and lets |v_k| reach sqrt(3) alpha (on Wang's own example the camera
//     travels 0.52 m in N Ts = 1 s, more than a Euclidean 0.5 m/s allows, and
//     0.40 m along x, which the box does). Absent: no speed rows.
//   visibility (11)–(14) (with the sign of (10) fixed: -b <= y <= b): for
//     every feature and step, the pinhole bounds of the corrected pixel of
//     Chesi (28) (constraint_atoms.h) are linear in the camera-frame point
//     c = R^T (h - t) (15): u >= m  <=>  fx X + skew Y + (cx + du(w) - m) Z >= 0,
//     and likewise for the other three sides (an image rectangle shrunk by
//     image_margin_px, asymmetric when the principal point is off-centre),
//     with the depth row Z >= max(min_depth_m, 0) beside them: (11)–(14) are
//     equivalent to (9)–(10) only for Z > 0.
//   occlusion (16): Wang's (16), e3^T R^T n < 0, constrains the rotation
//     only; it is neither necessary nor sufficient for a planar target to be
//     seen from its front (the features can satisfy (11)–(14) from behind the
//     plane). Nor does it hold along the geodesic whenever it holds at both
//     ends, as Wang claims: about a fixed axis it is a + r cos(theta - phi),
//     which can be positive strictly between two negative ends once its
//     positive lobe, 2 arccos(-a / r) long, is shorter than |theta_0|. What is
//     needed is that the camera centre stays on the visible side of the
//     target plane: n^T t(s) >= max_i n^T h_i, linear in t. For a planar
//     target (TargetPlaneHalfSpace) it is added as one more workspace
//     half-space, so the certificate carries it (after the user's
//     half-spaces).
//   workspace (Chesi (31)): n^T t >= offset, linear; obstacles: the sphere
//     is non-convex, so each is replaced by the tangent half-space at the
//     nearest point to the reference path (the previous solution), a
//     conservative convex restriction. The dead zone (catadioptric only) is
//     not in the QP but is certified.
// The samples are enforced with a small tightening (kPbvsImageTighteningPx,
// and kPbvsRelativeTightening of the reference for the metric kinds), so that
// the certificate, which is strict, has room between samples; when the
// certificate still finds a violation between two samples, the QP is solved
// again with that instant as one more constraint point (the position inside
// a step is also linear in t_k, t_{k+1}), up to kPbvsMaxExchangeRounds.
//
// Certification (CertifySampledMotion): every constraint atom
// (constraint_atoms.h) on the exact motion, over each step, by branch and
// bound with rigorous first- and second-derivative bounds of the atom along
// the held twist (ċ = -omega x c - v, c̈ = -omega x ċ for the camera-frame
// point c), so the certificate holds for every instant of [0, N Ts].
//
// Scope: a metric pose (target model or scale) and a pinhole camera (xi = 0):
// for the unified model the image bounds are not linear in c. Receding
// horizon (Wang Algorithm 1): PlanPbvsFrom re-plans from a measured pose.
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
