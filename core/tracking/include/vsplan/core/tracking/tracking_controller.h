#pragma once
// One execution of a plan on a robot, one control period at a time: the body
// of vsplan-robot's loop, without I/O (the robot adapter, DDS and the clock
// are the caller's).
//
// Each Step takes the measured pixels of the current view and the reference
// clock of this instant (or nothing when no fresh reference arrived within
// the watchdog deadline), and returns the saturated camera twist to send and
// the robot state:
//
//   idle          no reference yet; zero twist
//   tracking      the law runs
//   converged     the final reference is reached: over the last
//                 convergence_window steps, the mean of the error the camera
//                 can still remove (its projection L L^+ e on the range of the
//                 interaction matrix, in pixels) is within convergence_px
//                 RMS plus convergence_noise_factor standard errors of a
//                 window mean of the noise seen (sigma / sqrt(window): the
//                 mean of pure noise is not zero, and at 1 px over 50 steps
//                 it alone is about 0.2 px RMS), and the mean error itself within
//                 residual_floor_px + residual_noise_factor * sigma, sigma
//                 the pixel noise seen over the same window (the scatter of
//                 each feature's error about its window mean), so that a
//                 local minimum of IBVS is not taken for the goal; zero
//                 twist from then on. With noisy desired pixels no pose
//                 reproduces them all, so the error itself settles at the
//                 noise, not at zero: only its removable part can be asked
//                 to vanish. At the goal the error is the desired view's
//                 noise, sqrt(2) sigma RMS, inside the limit; a pose whose
//                 true image error exceeds floor + factor * sigma (the
//                 tolerance by which arrival is judged, 1 px + 2 sigma)
//                 shows a larger one. The desired pixels were recorded by
//                 the same camera, so its live noise stands for theirs.
//                 Away from the goal the state stays tracking: the caller's
//                 timeout ends such an execution.
//   aborted       Abort() was called; zero twist from the next step on
//   watchdog      tracking, and no fresh reference: zero twist from then on
//   lost_features fewer than min_features planned features usable (image
//                 mode), or no kinematic pose this period (pose mode); zero
//                 twist from then on
//
// Kinematics: the caller passes the robot's camera pose T_start_camera from
// its kinematics (metres, relative to the execution's start), when it has
// them; the controller takes it into the plan's frame,
// T_initial_camera = T_start_initial^-1 T_start_camera (tracked_plan.h).
//
// Obstacles (obstacle_guard.h): with the kinematic pose, the twist is kept
// out of every obstacle's safe sphere of the plan before it is saturated;
// without kinematics nothing guards the obstacles but the plan's certificate
// in the estimated scene.
//
// Modes (TrackedPlan::mode):
//   image  the laws below on the measured features;
//   pose   the planned pose path T_initial_camera(w) followed by the
//          kinematic pose (PoseTrackingTwist, control_laws.h): feed-forward
//          of the path's twist times dw/dt = lambda1 (1 - w) and the
//          proportional correction lambda2 of the pose error, camera frame;
//          on the final reference w = 1 and no feed-forward; converged once
//          the kinematic pose is within pose_convergence_m and
//          pose_convergence_deg of T_initial_camera(1) at each of the last
//          convergence_window steps. The features are still measured,
//          compared with the plan's (error_rms_px, usable_features) and
//          reported, but too few of them stops nothing: a probe's image
//          depends on which hypothesis is true. The law option is not used.
//
// Every state but idle and tracking is final for the execution (a new
// execution is a new controller).
//
// Laws of the image mode (control_laws.h) on virtual-plane features:
//   tracking  Shen–Chesi (43) towards s_p(w) with the feed-forward
//             lambda1 (1 - w) ds_p/dw (dw/dt of (42)); on the final reference
//             w = 1 and no feed-forward;
//   ibvs      the classic law -lambda2 L^+ (s - s_p(1)), straight to the
//             desired features whatever w says;
//   pbvs      classic PBVS (PbvsTwist, gain lambda2) from the current pose
//             to the plan's end pose, whatever w says: the current pose is
//             the one refined from the current view on the plan's structure
//             (Depths below), the desired one the planned pose at w = 1, so
//             the camera centre goes straight to the end of the plan. When
//             the refinement fails the planned pose stands in for the current
//             one and PBVS commands nothing that step.
// On a pure-rotation plan (structure known only as bearings, no depth) the
// tracking law commands the rotation alone (control_laws.h, TwistDofs);
// classic IBVS keeps all six components, at depths of metres_per_unit along
// the bearings.
//
// A moving target (Chaumette & Hutchinson 2006, Part I, "Target tracking"):
// the image error then obeys de/dt = L v + de/dt|target, and a proportional
// law lags a target moving at constant speed by (de/dt|target) / lambda2
// (4 mm/s at lambda2 = 2/s: 2 mm, several pixels); it never says converged.
// Wherever a law regulates to the desired view — the tracking law on the
// final reference, classic IBVS and PBVS throughout (they always go
// straight to it) — it therefore carries an integral estimate of that
// term, in twist space:
//   v = lambda2 u + mu R_camera_initial J,   u = the law's twist at unit
//   gain (-L^+ e for IBVS), J = the integral of R_initial_camera u dt, mu =
//   integral_factor * lambda2^2.
// J is kept in the plan's initial frame (the target's: the camera's
// orientation is the pose refined from the view), not the camera's: a
// conveyor's velocity is constant there, and PBVS keeps its straight line
// (the integral of a centre moving on a line lies on the line).
// With L known, de/dt = -lambda2 e - mu (integral of e): the poles are the
// roots of s^2 + lambda2 s + mu, critically damped (a double pole at
// -lambda2 / 2) at the default factor 1/4; a target at constant speed is
// followed without lag, and a still one is reached with an undershoot of
// e^-2 = 13.5 % of the error the final reference began with. With the
// depths off by a factor k the poles are those of s^2 + k lambda2 s + k mu:
// stable for every k > 0. The integral only grows while the twist is neither
// saturated nor changed by the obstacle guard (conditional integration, no
// wind-up), and each controller (each execution, each revision) begins with
// J = 0. Time is the reference clock's (its t_s); the pose mode has none (it
// regulates a kinematic pose, which a moving target does not move).
//
// Depths (Shen–Chesi (44), feature_depth.h): the current camera pose is
// refined from the current view on the plan's structure h_j (PnP by
// Gauss–Newton, warm-started from the previous step's pose), and the planned
// pose at w is used instead when that is not possible (fewer than 3 usable
// features, 2 on a pure rotation; a diverged refinement, residual above
// max_pose_residual): the current view follows the robot when it drifts off
// the plan, the planned pose is only the plan's belief.
//
// Thread-safety: an instance is not thread-safe.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "vsplan/core/control/camera_twist.h"
#include "vsplan/core/control/control_laws.h"
#include "vsplan/core/control/obstacle_guard.h"
#include "vsplan/core/path/sampled_motion.h"
#include "vsplan/core/tracking/planned_features.h"
#include "vsplan/core/tracking/reference_clock.h"
#include "vsplan/core/tracking/tracked_plan.h"

namespace vsplan {

enum class RobotState { kIdle, kTracking, kConverged, kAborted, kWatchdog, kLostFeatures };
// "idle", "tracking", "converged", "aborted", "watchdog", "lost_features".
std::string_view RobotStateName(RobotState state);
bool IsFinalState(RobotState state);

enum class ControlLaw { kTracking, kIbvs, kPbvs };
std::string_view ControlLawName(ControlLaw law);  // "tracking", "ibvs", "pbvs"
std::optional<ControlLaw> ParseControlLaw(std::string_view name);

enum class DepthSource { kCurrentView, kPlannedPose };
std::string_view DepthSourceName(DepthSource source);  // "current_view", "planned_pose"

struct ControllerOptions {
  ControlLaw law = ControlLaw::kTracking;
  TwistLimits limits;
  int min_features = 4;         // fewer usable planned features: lost_features
  double convergence_px = 0.2;  // RMS over features of the windowed mean removable error
  // ... plus this many standard errors of the window mean of the noise seen.
  double convergence_noise_factor = 3.0;
  // The windowed mean error's RMS over features must be within
  // residual_floor_px + residual_noise_factor * (the window's pixel noise).
  double residual_floor_px = 1.0;
  double residual_noise_factor = 2.0;
  int convergence_window = 50;      // control steps on the final reference
  double max_pose_residual = 0.05;  // virtual-plane RMS accepted from the pose refinement
  // kCurrentView: refine the pose from the view, the planned pose when that
  // fails; kPlannedPose: always the planned pose (for comparison).
  DepthSource depth_source = DepthSource::kCurrentView;
  // mu = integral_factor * lambda2^2 on the final reference (see above);
  // 0: the proportional law alone.
  double integral_factor = 0.25;
  bool obstacle_guard = true;  // with kinematics (Step's T_start_camera)
  ObstacleGuardOptions guard;
  // Pose mode: converged within these of the plan's end pose (kinematic).
  double pose_convergence_m = 0.001;
  double pose_convergence_deg = 0.1;
};

struct ControlStep {
  RobotState state = RobotState::kIdle;
  CameraTwist twist;          // saturated; zero unless tracking
  double w = 0.0;             // the path parameter tracked (1 on the final reference, for ibvs and pbvs)
  double t_s = 0.0;           // the reference's time
  int usable_features = 0;    // measured, liftable and planned at w
  double error_norm = 0.0;    // |s - s_p|, stacked virtual-plane vector (dimensionless)
  double error_rms_px = 0.0;  // RMS over usable features of |pixel - planned pixel|
  double saturation = 1.0;    // the factor applied by SaturateTwist
  bool guarded = false;       // the obstacle guard changed the twist
  DepthSource depth_source = DepthSource::kPlannedPose;
  MotionPose pose_estimate;  // T_initial_camera the depths were taken at (plan units); pose mode: the kinematic one
  // Pose mode: the kinematic pose's distance to the planned pose at w
  // (centres, metres; rotation angle, radians).
  double pose_error_m = 0.0;
  double pose_error_rad = 0.0;
};

class TrackingController {
 public:
  // Preconditions (checked): ValidateTrackedPlan(plan) passes; options
  // min_features >= 1, convergence_window >= 1, limits > 0.
  TrackingController(TrackedPlan plan, const ControllerOptions& options);

  // `measured` is indexed by correspondence index (TrackedPlan::scene
  // .correspondence_index); an index beyond its size is not measured.
  // `T_start_camera`: the camera relative to the execution's start from the
  // robot's kinematics (metres), when it has them.
  ControlStep Step(std::span<const std::optional<Eigen::Vector2d>> measured,
                   const std::optional<ReferenceClock>& reference,
                   const std::optional<Eigen::Isometry3d>& T_start_camera = std::nullopt);

  // Zero twist from the next Step on, state aborted (unless converged).
  void Abort();

  RobotState state() const { return state_; }
  const TrackedPlan& plan() const { return plan_; }

 private:
  struct Usable {
    std::vector<int> feature;                 // plan feature index
    std::vector<Eigen::Vector2d> current;     // s, virtual plane
    std::vector<Eigen::Vector2d> planned;     // s_p(w)
    std::vector<Eigen::Vector2d> derivative;  // ds_p/dw
    std::vector<Eigen::Vector3d> points;      // h_j
    std::vector<double> depths;               // z_j, metres
    void Clear();
  };

  // The two modes' steps; `kinematic` is T_initial_camera (metres).
  ControlStep StepImage(std::span<const std::optional<Eigen::Vector2d>> measured,
                        const std::optional<ReferenceClock>& reference, const std::optional<MotionPose>& kinematic);
  ControlStep StepPose(std::span<const std::optional<Eigen::Vector2d>> measured,
                       const std::optional<ReferenceClock>& reference, const std::optional<MotionPose>& kinematic);
  // The obstacle guard (with kinematics), then saturation, into step.
  void GuardAndSaturate(const CameraTwist& twist, const std::optional<MotionPose>& kinematic, ControlStep* step) const;
  // Pose mode: the pose error's window on the final reference.
  bool PoseConvergedAfter(const ControlStep& step);
  void CollectUsable(std::span<const std::optional<Eigen::Vector2d>> measured, const PlannedFeatures& planned,
                     ControlStep* step);
  void EstimateDepths(const PlannedFeatures& planned, ControlStep* step);
  bool ConvergedAfter(std::span<const std::optional<Eigen::Vector2d>> measured, const PlannedFeatures& planned);
  // The final reference's law: lambda2 u + mu J (see above), J advanced by
  // u dt; the caller undoes the advance when the twist is then saturated or
  // guarded (UndoIntegralAdvance).
  CameraTwist FinalTwist(const CameraTwist& unit_gain_twist, const ReferenceClock& reference);
  void UndoIntegralAdvance();
  // Per usable feature, its part of L L^+ (s - s_p) in pixels (the law's
  // components only).
  std::vector<Eigen::Vector2d> RemovableErrorPx() const;
  TwistDofs Dofs() const;

  TrackedPlan plan_;
  ControllerOptions options_;
  RobotState state_ = RobotState::kIdle;
  bool abort_requested_ = false;
  PlannedFeatures planned_;
  PlannedFeatures desired_;  // s_p(1), for ibvs and the final reference
  MotionPose pose_estimate_;
  Usable usable_;
  // Convergence window: a ring of the last convergence_window steps' pixel
  // errors and removable errors, one per plan feature (nullopt where it was
  // not usable).
  struct FeatureErrors {
    Eigen::Vector2d error_px;
    Eigen::Vector2d removable_px;
  };
  std::vector<std::vector<std::optional<FeatureErrors>>> window_;
  int window_next_ = 0;
  int window_filled_ = 0;
  int pose_steps_within_ = 0;  // consecutive final steps within the pose bounds
  // The final reference's integral J of the unit-gain twist (plan's initial
  // frame, m and rad) and the reference time of its last step.
  Vector6d twist_integral_ = Vector6d::Zero();
  Vector6d last_integral_advance_ = Vector6d::Zero();
  std::optional<double> integral_time_s_;
};

}  // namespace vsplan
