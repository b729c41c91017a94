#include "vsplan/core/tracking/tracking_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "vsplan/core/base/result.h"
#include "vsplan/core/control/control_laws.h"
#include "vsplan/core/control/feature_depth.h"
#include "vsplan/core/control/interaction_matrix.h"
#include "vsplan/core/geometry/rotation.h"

namespace vsplan {

std::string_view RobotStateName(RobotState state) {
  switch (state) {
    case RobotState::kIdle:
      return "idle";
    case RobotState::kTracking:
      return "tracking";
    case RobotState::kConverged:
      return "converged";
    case RobotState::kAborted:
      return "aborted";
    case RobotState::kWatchdog:
      return "watchdog";
    case RobotState::kLostFeatures:
      return "lost_features";
  }
  return "unknown";
}

bool IsFinalState(RobotState state) { return state != RobotState::kIdle && state != RobotState::kTracking; }

std::string_view ControlLawName(ControlLaw law) {
  switch (law) {
    case ControlLaw::kTracking:
      return "tracking";
    case ControlLaw::kIbvs:
      return "ibvs";
    case ControlLaw::kPbvs:
      return "pbvs";
  }
  return "unknown";
}

std::optional<ControlLaw> ParseControlLaw(std::string_view name) {
  if (name == "tracking") return ControlLaw::kTracking;
  if (name == "ibvs") return ControlLaw::kIbvs;
  if (name == "pbvs") return ControlLaw::kPbvs;
  return std::nullopt;
}

std::string_view DepthSourceName(DepthSource source) {
  return source == DepthSource::kCurrentView ? "current_view" : "planned_pose";
}

void TrackingController::Usable::Clear() {
  feature.clear();
  current.clear();
  planned.clear();
  derivative.clear();
  points.clear();
  depths.clear();
}

TrackingController::TrackingController(TrackedPlan plan, const ControllerOptions& options)
    : plan_(std::move(plan)), options_(options) {
  VSPLAN_CHECK(!ValidateTrackedPlan(plan_).has_value());
  VSPLAN_CHECK(options_.min_features >= 1 && options_.convergence_window >= 1);
  VSPLAN_CHECK(options_.integral_factor >= 0.0 && std::isfinite(options_.integral_factor));
  VSPLAN_CHECK(options_.convergence_noise_factor >= 0.0 && std::isfinite(options_.convergence_noise_factor));
  VSPLAN_CHECK(options_.limits.max_linear_mps > 0.0 && options_.limits.max_angular_radps > 0.0);
  EvaluatePlannedFeatures(plan_, 1.0, &desired_);
  pose_estimate_ = PlannedPoseAndRate(plan_, 0.0).pose;
  window_.assign(options_.convergence_window, {});
}

void TrackingController::Abort() { abort_requested_ = true; }

void TrackingController::CollectUsable(std::span<const std::optional<Eigen::Vector2d>> measured,
                                       const PlannedFeatures& planned, ControlStep* step) {
  usable_.Clear();
  double squared_px = 0.0, squared_virtual = 0.0;
  const PlanningScene& scene = plan_.scene;
  for (int j = 0; j < static_cast<int>(planned.features.size()); ++j) {
    const std::size_t index = static_cast<std::size_t>(scene.correspondence_index[j]);
    const PlannedFeature& target = planned.features[j];
    if (index >= measured.size() || !measured[index] || !target.virtual_point) continue;
    const std::optional<Eigen::Vector2d> lifted = scene.camera.LiftToVirtualPlane(*measured[index]);
    if (!lifted) continue;
    usable_.feature.push_back(j);
    usable_.current.push_back(*lifted);
    usable_.planned.push_back(*target.virtual_point);
    usable_.derivative.push_back(target.virtual_derivative_dw);
    usable_.points.push_back(scene.points_initial[j]);
    squared_px += (*measured[index] - *target.pixel).squaredNorm();
    squared_virtual += (*lifted - *target.virtual_point).squaredNorm();
  }
  const int n = static_cast<int>(usable_.feature.size());
  step->usable_features = n;
  step->error_norm = std::sqrt(squared_virtual);
  step->error_rms_px = n > 0 ? std::sqrt(squared_px / n) : 0.0;
}

void TrackingController::EstimateDepths(const PlannedFeatures& planned, ControlStep* step) {
  PoseRefinementOptions refinement_options;
  refinement_options.estimate_translation = !plan_.scene.bearing_only;
  const std::optional<PoseRefinement> refined =
      options_.depth_source == DepthSource::kCurrentView
          ? RefineCameraPose(usable_.points, usable_.current, pose_estimate_, refinement_options)
          : std::nullopt;
  if (refined && refined->rms_residual <= options_.max_pose_residual) {
    pose_estimate_ = refined->pose;
    step->depth_source = DepthSource::kCurrentView;
  } else {
    pose_estimate_ = planned.pose;
    step->depth_source = DepthSource::kPlannedPose;
  }
  step->pose_estimate = pose_estimate_;
  usable_.depths.resize(usable_.points.size());
  for (std::size_t k = 0; k < usable_.points.size(); ++k) {
    double depth = FeatureDepth(pose_estimate_, usable_.points[k], plan_.metres_per_unit);
    // A point the refined pose puts behind the camera is seen in front: fall
    // back to its planned depth.
    if (!(depth > 0.0)) depth = FeatureDepth(planned.pose, usable_.points[k], plan_.metres_per_unit);
    usable_.depths[k] = depth;
  }
}

std::vector<Eigen::Vector2d> TrackingController::RemovableErrorPx() const {
  const std::size_t n = usable_.current.size();
  std::vector<Eigen::Vector2d> error(n);
  for (std::size_t k = 0; k < n; ++k) error[k] = usable_.current[k] - usable_.planned[k];
  // The twist (per unit gain) the law commands against this error, with the
  // law's own components.
  Vector6d x = Vector6d::Zero();
  if (Dofs() == TwistDofs::kRotationOnly) {
    x.tail<3>() = SolveInteractionRotation(usable_.current, error);
  } else {
    x = SolveInteraction(usable_.current, usable_.depths, error);
  }
  std::vector<Eigen::Vector2d> removable(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d& m = usable_.current[k];
    Eigen::Matrix<double, 2, 3> d_pixel;  // the inverse lift's Jacobian at m
    const bool projectable = plan_.scene.camera.Project(Eigen::Vector3d(m.x(), m.y(), 1.0), &d_pixel).has_value();
    removable[k] = projectable
                       ? Eigen::Vector2d(d_pixel.leftCols<2>() * (PointInteractionMatrix(m, usable_.depths[k]) * x))
                       : Eigen::Vector2d::Zero();
  }
  return removable;
}

TwistDofs TrackingController::Dofs() const {
  // A pure-rotation plan knows no depth: the tracking law turns the camera
  // only. Classic IBVS stays the classic law (all six components).
  return options_.law == ControlLaw::kTracking && plan_.scene.bearing_only ? TwistDofs::kRotationOnly
                                                                           : TwistDofs::kFull;
}

namespace {

struct WindowStatistics {
  int features = 0;               // with at least one sample in the window
  double error_rms_px = 0.0;      // RMS over features of the window-mean error
  double removable_rms_px = 0.0;  // RMS over features of the window-mean removable error
  double noise_sigma_px = 0.0;    // per-coordinate scatter of the errors about their means
};

template <class Window>
WindowStatistics Statistics(const Window& window, std::size_t feature_count) {
  WindowStatistics statistics;
  double error_squared = 0.0, removable_squared = 0.0, scatter_squared = 0.0;
  int scatter_dof = 0;
  for (std::size_t j = 0; j < feature_count; ++j) {
    Eigen::Vector2d error_sum = Eigen::Vector2d::Zero(), removable_sum = Eigen::Vector2d::Zero();
    int count = 0;
    for (const auto& errors : window) {
      if (!errors[j]) continue;
      error_sum += errors[j]->error_px;
      removable_sum += errors[j]->removable_px;
      ++count;
    }
    if (count == 0) continue;
    const Eigen::Vector2d error_mean = error_sum / count;
    for (const auto& errors : window) {
      if (errors[j]) scatter_squared += (errors[j]->error_px - error_mean).squaredNorm();
    }
    scatter_dof += 2 * (count - 1);
    error_squared += error_mean.squaredNorm();
    removable_squared += (removable_sum / count).squaredNorm();
    ++statistics.features;
  }
  if (statistics.features == 0) return statistics;
  statistics.error_rms_px = std::sqrt(error_squared / statistics.features);
  statistics.removable_rms_px = std::sqrt(removable_squared / statistics.features);
  statistics.noise_sigma_px = scatter_dof > 0 ? std::sqrt(scatter_squared / scatter_dof) : 0.0;
  return statistics;
}

}  // namespace

bool TrackingController::ConvergedAfter(std::span<const std::optional<Eigen::Vector2d>> measured,
                                        const PlannedFeatures& planned) {
  const std::vector<Eigen::Vector2d> removable = RemovableErrorPx();
  std::vector<std::optional<FeatureErrors>>& slot = window_[window_next_];
  slot.assign(planned.features.size(), std::nullopt);
  for (std::size_t k = 0; k < usable_.feature.size(); ++k) {
    const int j = usable_.feature[k];
    const std::size_t index = static_cast<std::size_t>(plan_.scene.correspondence_index[j]);
    slot[j] = FeatureErrors{*measured[index] - *planned.features[j].pixel, removable[k]};
  }
  window_next_ = (window_next_ + 1) % options_.convergence_window;
  window_filled_ = std::min(window_filled_ + 1, options_.convergence_window);
  if (window_filled_ < options_.convergence_window) return false;
  const WindowStatistics statistics = Statistics(window_, planned.features.size());
  if (statistics.features == 0) return false;
  const double residual_limit_px =
      options_.residual_floor_px + options_.residual_noise_factor * statistics.noise_sigma_px;
  const double removable_limit_px =
      options_.convergence_px + options_.convergence_noise_factor * statistics.noise_sigma_px /
                                    std::sqrt(static_cast<double>(options_.convergence_window));
  return statistics.removable_rms_px <= removable_limit_px && statistics.error_rms_px <= residual_limit_px;
}

ControlStep TrackingController::Step(std::span<const std::optional<Eigen::Vector2d>> measured,
                                     const std::optional<ReferenceClock>& reference,
                                     const std::optional<Eigen::Isometry3d>& T_start_camera) {
  if (abort_requested_ && state_ != RobotState::kConverged) state_ = RobotState::kAborted;
  if (state_ == RobotState::kTracking && !reference) state_ = RobotState::kWatchdog;
  if (state_ == RobotState::kIdle && reference) state_ = RobotState::kTracking;
  const std::optional<MotionPose> kinematic =
      T_start_camera ? std::optional<MotionPose>(CameraInPlanFrame(plan_, *T_start_camera)) : std::nullopt;
  return plan_.mode == TrackingMode::kPose ? StepPose(measured, reference, kinematic)
                                           : StepImage(measured, reference, kinematic);
}

void TrackingController::GuardAndSaturate(const CameraTwist& twist, const std::optional<MotionPose>& kinematic,
                                          ControlStep* step) const {
  CameraTwist guarded = twist;
  if (options_.obstacle_guard && kinematic && !plan_.obstacles.empty()) {
    const GuardedTwist result = GuardTwist(twist, *kinematic, plan_.obstacles, options_.guard);
    guarded = result.twist;
    step->guarded = result.modified;
  }
  step->saturation = SaturationFactor(guarded, options_.limits);
  step->twist = SaturateTwist(guarded, options_.limits);
}

ControlStep TrackingController::StepImage(std::span<const std::optional<Eigen::Vector2d>> measured,
                                          const std::optional<ReferenceClock>& reference,
                                          const std::optional<MotionPose>& kinematic) {
  ControlStep step;
  const bool to_desired = options_.law != ControlLaw::kTracking || (reference && reference->final);
  step.w = to_desired ? 1.0 : (reference ? std::clamp(reference->w, 0.0, 1.0) : planned_.w);
  step.t_s = reference ? reference->t_s : 0.0;
  const PlannedFeatures* planned = &desired_;
  if (!to_desired) {
    EvaluatePlannedFeatures(plan_, step.w, &planned_);
    planned = &planned_;
  }
  CollectUsable(measured, *planned, &step);
  const int needed = std::min(options_.min_features, static_cast<int>(plan_.scene.points_initial.size()));
  if (state_ == RobotState::kTracking && step.usable_features < needed) state_ = RobotState::kLostFeatures;
  step.pose_estimate = pose_estimate_;
  if (state_ != RobotState::kTracking) {
    step.state = state_;
    return step;
  }

  EstimateDepths(*planned, &step);
  const TwistDofs dofs = Dofs();
  CameraTwist twist;
  if (options_.law == ControlLaw::kPbvs) {
    twist = FinalTwist(PbvsTwist(pose_estimate_, desired_.pose, plan_.metres_per_unit, 1.0), *reference);
  } else if (to_desired) {
    twist = FinalTwist(IbvsTwist(usable_.current, usable_.planned, usable_.depths, 1.0, dofs), *reference);
  } else {
    twist = TrackingTwist(usable_.current, usable_.planned, usable_.derivative, usable_.depths,
                          PathRate(reference->lambda1_per_s, step.w), reference->lambda2_per_s, dofs);
  }
  GuardAndSaturate(twist, kinematic, &step);
  if (step.saturation < 1.0 || step.guarded) UndoIntegralAdvance();
  if (to_desired && ConvergedAfter(measured, *planned)) {
    state_ = RobotState::kConverged;
    step.twist = CameraTwist{};
  }
  step.state = state_;
  return step;
}

CameraTwist TrackingController::FinalTwist(const CameraTwist& unit_gain_twist, const ReferenceClock& reference) {
  const double lambda = reference.lambda2_per_s;
  const Eigen::Matrix3d& R_initial_camera = pose_estimate_.R_initial_camera;
  // The first final step has no interval behind it; a late reference (an
  // interval beyond the watchdog's) is not integrated over its whole gap.
  const double dt_s = integral_time_s_ ? std::clamp(reference.t_s - *integral_time_s_, 0.0, 0.1) : 0.0;
  integral_time_s_ = reference.t_s;
  last_integral_advance_ << R_initial_camera * unit_gain_twist.linear_camera_mps,
      R_initial_camera * unit_gain_twist.angular_camera_radps;
  last_integral_advance_ *= dt_s;
  twist_integral_ += last_integral_advance_;
  const double mu = options_.integral_factor * lambda * lambda;
  const Eigen::Matrix3d R_camera_initial = R_initial_camera.transpose();
  return CameraTwist{
      lambda * unit_gain_twist.linear_camera_mps + mu * (R_camera_initial * twist_integral_.head<3>()),
      lambda * unit_gain_twist.angular_camera_radps + mu * (R_camera_initial * twist_integral_.tail<3>())};
}

void TrackingController::UndoIntegralAdvance() {
  twist_integral_ -= last_integral_advance_;
  last_integral_advance_.setZero();
}

bool TrackingController::PoseConvergedAfter(const ControlStep& step) {
  const bool within = step.pose_error_m <= options_.pose_convergence_m &&
                      step.pose_error_rad <= options_.pose_convergence_deg * std::numbers::pi / 180.0;
  pose_steps_within_ = within ? pose_steps_within_ + 1 : 0;
  return pose_steps_within_ >= options_.convergence_window;
}

ControlStep TrackingController::StepPose(std::span<const std::optional<Eigen::Vector2d>> measured,
                                         const std::optional<ReferenceClock>& reference,
                                         const std::optional<MotionPose>& kinematic) {
  ControlStep step;
  const bool final = reference && reference->final;
  step.w = final ? 1.0 : (reference ? std::clamp(reference->w, 0.0, 1.0) : planned_.w);
  step.t_s = reference ? reference->t_s : 0.0;
  // The features are measured and compared with the plan's, not acted on.
  EvaluatePlannedFeatures(plan_, step.w, &planned_);
  CollectUsable(measured, planned_, &step);
  // The signal this mode tracks is the kinematic pose.
  if (state_ == RobotState::kTracking && !kinematic) state_ = RobotState::kLostFeatures;
  if (kinematic) {
    const double units_per_metre = 1.0 / plan_.metres_per_unit;
    step.pose_estimate = {kinematic->R_initial_camera, units_per_metre * kinematic->t_initial_camera};
  }
  if (state_ != RobotState::kTracking) {
    step.state = state_;
    return step;
  }

  const PlannedPoseRate rate = PlannedPoseAndRate(plan_, step.w);
  const MotionPose planned{rate.pose.R_initial_camera, plan_.metres_per_unit * rate.pose.t_initial_camera};
  CameraTwist feed_forward;  // none on the final reference: regulate to the end pose
  if (!final) {
    const CameraTwist per_w = PlannedTwistPerW(rate, plan_.metres_per_unit);
    const double path_rate = PathRate(reference->lambda1_per_s, step.w);
    feed_forward = {path_rate * per_w.linear_camera_mps, path_rate * per_w.angular_camera_radps};
  }
  step.pose_error_m = (planned.t_initial_camera - kinematic->t_initial_camera).norm();
  step.pose_error_rad = LogSO3(kinematic->R_initial_camera.transpose() * planned.R_initial_camera).norm();
  GuardAndSaturate(PoseTrackingTwist(*kinematic, planned, feed_forward, reference->lambda2_per_s), kinematic, &step);
  if (final && PoseConvergedAfter(step)) {
    state_ = RobotState::kConverged;
    step.twist = CameraTwist{};
  }
  step.state = state_;
  return step;
}

}  // namespace vsplan
