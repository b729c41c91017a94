// The tracking controller in closed loop with the eye-in-hand simulator on a
// scene known exactly, and its safety states.

#include "vsplan/core/tracking/tracking_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tracking_test_support.h"
#include "vsplan/core/sim/eye_in_hand_simulator.h"
#include "vsplan/core/sim/synthetic_scene.h"

namespace vsplan {
namespace {

using testing_support::BentPathPlan;
using testing_support::FisheyeCamera;
using testing_support::PinholeCamera;

constexpr double kPeriodS = 0.01;

struct LoopResult {
  RobotState state = RobotState::kIdle;
  int steps = 0;
  double max_translation_deviation_m = 0.0;  // |t_true - t_planned(w)| over the run
  double max_rotation_deviation_deg = 0.0;
  MotionPose final_pose;
  int current_view_steps = 0;
  double final_twist_norm = 0.0;  // |(v, omega)| of the last step
};

// The service's clock of Shen–Chesi (42).
ReferenceClock Clock(int k, double lambda1, double lambda2) { return ClockAt(k * kPeriodS, lambda1, lambda2); }

LoopResult RunLoop(const TrackedPlan& plan, const ControllerOptions& options, int max_steps,
                   const PixelNoise& noise = {}) {
  EyeInHandSimulator sim(plan.scene.camera.intrinsics(), plan.scene.points_initial, noise);
  TrackingController controller(plan, options);
  LoopResult result;
  for (int k = 0; k < max_steps; ++k) {
    const CameraView view = sim.Observe();
    const ControlStep step = controller.Step(view.pixels, Clock(k, 1.0, 3.0));
    result.steps = k + 1;
    result.state = step.state;
    if (step.depth_source == DepthSource::kCurrentView) ++result.current_view_steps;
    const PlannedPoseRate planned = PlannedPoseAndRate(plan, step.w);
    result.max_translation_deviation_m = std::max(result.max_translation_deviation_m,
                                                  (sim.pose().t_initial_camera - planned.pose.t_initial_camera).norm());
    result.max_rotation_deviation_deg =
        std::max(result.max_rotation_deviation_deg,
                 RotationErrorDeg(sim.pose().R_initial_camera, planned.pose.R_initial_camera));
    result.final_twist_norm = step.twist.Stacked().norm();
    if (IsFinalState(step.state)) break;
    sim.Apply(step.twist, kPeriodS);
  }
  result.final_pose = sim.pose();
  return result;
}

TEST(TrackingControllerTest, FollowsThePlannedPathAndConverges) {
  for (const CameraIntrinsics& camera : {PinholeCamera(), FisheyeCamera()}) {
    const TrackedPlan plan = BentPathPlan(camera);
    const LoopResult run = RunLoop(plan, ControllerOptions{}, 3000);
    EXPECT_EQ(run.state, RobotState::kConverged);
    // The feed-forward carries the camera along the path: the feedback only
    // corrects the zero-order hold of each 10 ms period.
    EXPECT_LT(run.max_translation_deviation_m, 1e-3);
    EXPECT_LT(run.max_rotation_deviation_deg, 0.1);
    EXPECT_LT((run.final_pose.t_initial_camera - plan.scene.t_initial_desired).norm(), 1e-3);
    EXPECT_LT(RotationErrorDeg(run.final_pose.R_initial_camera, plan.scene.R_initial_desired), 0.05);
    // Nine points in view throughout: the depths come from the current view.
    EXPECT_EQ(run.current_view_steps, run.steps);
  }
}

TEST(TrackingControllerTest, IbvsGoesStraightToTheDesiredFeatures) {
  ControllerOptions options;
  options.law = ControlLaw::kIbvs;
  const TrackedPlan plan = BentPathPlan(PinholeCamera());
  const LoopResult run = RunLoop(plan, options, 3000);
  EXPECT_EQ(run.state, RobotState::kConverged);
  EXPECT_LT((run.final_pose.t_initial_camera - plan.scene.t_initial_desired).norm(), 1e-3);
}

// A desired view no camera pose reproduces (alternating 2 px offsets, not a
// rigid motion's image): IBVS settles where its removable error vanishes,
// 2 px RMS from the desired pixels. Without noise that is no arrival (the
// limit is the 1 px floor): the state stays tracking. With 1 px of noise the
// limit is 1 + 2 * 1 px, the tolerance by which arrival is judged, and the
// same rest is accepted; so is the exact goal under that noise.
TrackedPlan UnreachableDesiredView(double offset_px) {
  TrackedPlan plan = BentPathPlan(PinholeCamera());
  for (std::size_t j = 0; j < plan.scene.pixel_correction_desired.size(); ++j) {
    plan.scene.pixel_correction_desired[j] = Eigen::Vector2d(j % 2 == 0 ? offset_px : -offset_px, 0.0);
  }
  return plan;
}

TEST(TrackingControllerTest, ARestAwayFromTheDesiredViewIsNotConvergedWithoutNoise) {
  ControllerOptions options;
  options.law = ControlLaw::kIbvs;
  const LoopResult run = RunLoop(UnreachableDesiredView(2.0), options, 3000);
  EXPECT_EQ(run.state, RobotState::kTracking);
  EXPECT_LT(run.final_twist_norm, 1e-4);  // at rest: only the residual is left
}

TEST(TrackingControllerTest, TheResidualLimitGrowsWithTheNoiseSeen) {
  ControllerOptions options;
  options.law = ControlLaw::kIbvs;
  const PixelNoise noise{NoiseDistribution::kGaussian, 1.0, 7};
  EXPECT_EQ(RunLoop(UnreachableDesiredView(2.0), options, 3000, noise).state, RobotState::kConverged);
  EXPECT_EQ(RunLoop(UnreachableDesiredView(4.0), options, 3000, noise).state, RobotState::kTracking);
  EXPECT_EQ(RunLoop(BentPathPlan(PinholeCamera()), options, 3000, noise).state, RobotState::kConverged);
}

TEST(TrackingControllerTest, PbvsGoesStraightToThePlansEndPose) {
  ControllerOptions options;
  options.law = ControlLaw::kPbvs;
  const TrackedPlan plan = BentPathPlan(PinholeCamera());
  EyeInHandSimulator sim(plan.scene.camera.intrinsics(), plan.scene.points_initial, PixelNoise{});
  TrackingController controller(plan, options);
  const Eigen::Vector3d start = sim.pose().t_initial_camera, goal = plan.scene.t_initial_desired;
  const Eigen::Vector3d direction = (goal - start).normalized();
  double max_off_line = 0.0;
  RobotState state = RobotState::kIdle;
  int current_view_steps = 0, steps = 0;
  for (; steps < 3000 && !IsFinalState(state); ++steps) {
    const ControlStep step = controller.Step(sim.Observe().pixels, Clock(steps, 1.0, 3.0));
    state = step.state;
    if (step.depth_source == DepthSource::kCurrentView) ++current_view_steps;
    sim.Apply(step.twist, kPeriodS);
    const Eigen::Vector3d offset = sim.pose().t_initial_camera - start;
    max_off_line = std::max(max_off_line, (offset - offset.dot(direction) * direction).norm());
  }
  EXPECT_EQ(state, RobotState::kConverged);
  EXPECT_EQ(current_view_steps, steps);  // the current pose is refined from the view
  EXPECT_LT((sim.pose().t_initial_camera - goal).norm(), 1e-3);
  EXPECT_LT(RotationErrorDeg(sim.pose().R_initial_camera, plan.scene.R_initial_desired), 0.05);
  // The camera centre stays on the straight line to the end pose.
  EXPECT_LT(max_off_line, 1e-3 * (goal - start).norm());
}

// A target on a conveyor, 1 cm/s across the view (start frame): the desired
// camera moves with it, T_start_desired translated by tau v. The law's
// gain is 3/s: a proportional law lags by 3.3 mm.
struct DriftRun {
  RobotState state = RobotState::kIdle;
  double final_time_s = 0.0;
  double final_error_m = 0.0;  // the camera centre from the drifted desired one
  double final_error_deg = 0.0;
};

DriftRun RunDrifting(ControlLaw law, double integral_factor) {
  const TrackedPlan plan = BentPathPlan(PinholeCamera());
  Disturbances drift;
  drift.target_drift_mps = Eigen::Vector3d(0.01, 0.0, 0.0);
  EyeInHandSimulator sim(plan.scene.camera.intrinsics(), plan.scene.points_initial, PixelNoise{}, MotionPose{}, drift);
  sim.BeginExecution();
  ControllerOptions options;
  options.law = law;
  options.integral_factor = integral_factor;
  TrackingController controller(plan, options);
  DriftRun run;
  for (int k = 0; k < 4000 && !IsFinalState(run.state); ++k) {
    const ControlStep step = controller.Step(sim.Observe().pixels, Clock(k, 1.0, 3.0));
    run.state = step.state;
    sim.Apply(step.twist, kPeriodS);
  }
  run.final_time_s = sim.time_s();
  const Eigen::Vector3d desired = plan.scene.t_initial_desired + sim.TargetOffsetM();
  run.final_error_m = (sim.pose().t_initial_camera - desired).norm();
  run.final_error_deg = RotationErrorDeg(sim.pose().R_initial_camera, plan.scene.R_initial_desired);
  return run;
}

TEST(TrackingControllerTest, AMovingTargetIsFollowedWithoutLagByTheIntegral) {
  for (const ControlLaw law : {ControlLaw::kTracking, ControlLaw::kIbvs, ControlLaw::kPbvs}) {
    SCOPED_TRACE(std::string(ControlLawName(law)));
    // The proportional law alone trails the target by v / lambda2 = 3.3 mm
    // (the removable error never vanishes: no convergence in 40 s).
    const DriftRun proportional = RunDrifting(law, 0.0);
    EXPECT_EQ(proportional.state, RobotState::kTracking);
    EXPECT_NEAR(proportional.final_error_m, 0.01 / 3.0, 0.6e-3);
    // With the integral the lag goes: converged, on the moving view.
    const DriftRun integral = RunDrifting(law, 0.25);
    EXPECT_EQ(integral.state, RobotState::kConverged);
    EXPECT_LT(integral.final_error_m, 0.3e-3);
    EXPECT_LT(integral.final_error_deg, 0.05);
  }
}

TEST(TrackingControllerTest, TheIntegralKeepsAStillTargetsArrival) {
  // The undershoot is e^-2 of the error left at the final reference and
  // decays at lambda2 / 2: the arrival is as exact, and at most a few
  // seconds later than the proportional law's.
  const TrackedPlan plan = BentPathPlan(PinholeCamera());
  for (const double factor : {0.0, 0.25}) {
    ControllerOptions options;
    options.law = ControlLaw::kIbvs;
    options.integral_factor = factor;
    const LoopResult run = RunLoop(plan, options, 3000);
    EXPECT_EQ(run.state, RobotState::kConverged);
    EXPECT_LT((run.final_pose.t_initial_camera - plan.scene.t_initial_desired).norm(), 1e-3);
    EXPECT_LT(run.steps, 1500);
  }
}

std::vector<std::optional<Eigen::Vector2d>> InitialView(const TrackedPlan& plan) {
  EyeInHandSimulator sim(plan.scene.camera.intrinsics(), plan.scene.points_initial, PixelNoise{});
  return sim.Observe().pixels;
}

TEST(ReferenceClockTest, FollowsShenChesi42AndAdvancesExactly) {
  const ReferenceClock c = ClockAt(2.0, 0.5, 1.0);
  EXPECT_DOUBLE_EQ(c.w, 1.0 - std::exp(-1.0));
  EXPECT_FALSE(c.final);
  // Advancing the clock at t by dt is the clock at t + dt.
  const ReferenceClock advanced = AdvanceClock(c, 0.37);
  EXPECT_NEAR(advanced.w, ClockAt(2.37, 0.5, 1.0).w, 1e-15);
  EXPECT_DOUBLE_EQ(advanced.t_s, 2.37);
  // Final once 1 - w <= 1e-3: t >= ln(1000) / lambda1 = 13.8155 s.
  EXPECT_FALSE(ClockAt(13.81, 0.5, 1.0).final);
  const ReferenceClock last = ClockAt(13.82, 0.5, 1.0);
  EXPECT_TRUE(last.final);
  EXPECT_EQ(last.w, 1.0);
  EXPECT_EQ(AdvanceClock(last, 1.0).w, 1.0);
}

TEST(TrackingControllerTest, IdleUntilAReferenceThenWatchdogWhenReferencesStop) {
  const TrackedPlan plan = BentPathPlan(PinholeCamera());
  const auto view = InitialView(plan);
  TrackingController controller(plan, ControllerOptions{});
  ControlStep step = controller.Step(view, std::nullopt);
  EXPECT_EQ(step.state, RobotState::kIdle);
  EXPECT_TRUE(step.twist.IsZero());
  step = controller.Step(view, Clock(1, 1.0, 3.0));
  EXPECT_EQ(step.state, RobotState::kTracking);
  EXPECT_FALSE(step.twist.IsZero());  // the feed-forward moves it at once
  step = controller.Step(view, std::nullopt);
  EXPECT_EQ(step.state, RobotState::kWatchdog);
  EXPECT_TRUE(step.twist.IsZero());
  // Latched: fresh references do not restart a tripped execution.
  step = controller.Step(view, Clock(3, 1.0, 3.0));
  EXPECT_EQ(step.state, RobotState::kWatchdog);
  EXPECT_TRUE(step.twist.IsZero());
}

TEST(TrackingControllerTest, AbortStopsAtTheNextStep) {
  const TrackedPlan plan = BentPathPlan(PinholeCamera());
  const auto view = InitialView(plan);
  TrackingController controller(plan, ControllerOptions{});
  EXPECT_EQ(controller.Step(view, Clock(1, 1.0, 3.0)).state, RobotState::kTracking);
  controller.Abort();
  const ControlStep step = controller.Step(view, Clock(2, 1.0, 3.0));
  EXPECT_EQ(step.state, RobotState::kAborted);
  EXPECT_TRUE(step.twist.IsZero());
}

TEST(TrackingControllerTest, LostFeaturesBelowTheThreshold) {
  const TrackedPlan plan = BentPathPlan(PinholeCamera());
  auto view = InitialView(plan);
  for (std::size_t j = 3; j < view.size(); ++j) view[j].reset();  // 3 of 9 left
  TrackingController controller(plan, ControllerOptions{});
  const ControlStep step = controller.Step(view, Clock(1, 1.0, 3.0));
  EXPECT_EQ(step.state, RobotState::kLostFeatures);
  EXPECT_EQ(step.usable_features, 3);
  EXPECT_TRUE(step.twist.IsZero());
}

TEST(TrackingControllerTest, PlannedPoseGivesTheDepthsWhenTheViewCannot) {
  const TrackedPlan plan = BentPathPlan(PinholeCamera());
  auto view = InitialView(plan);
  for (std::size_t j = 2; j < view.size(); ++j) view[j].reset();  // 2 points: no PnP
  ControllerOptions options;
  options.min_features = 2;
  TrackingController controller(plan, options);
  const ControlStep step = controller.Step(view, Clock(1, 1.0, 3.0));
  EXPECT_EQ(step.state, RobotState::kTracking);
  EXPECT_EQ(step.depth_source, DepthSource::kPlannedPose);
  // With all nine the current view gives them.
  TrackingController full(plan, ControllerOptions{});
  EXPECT_EQ(full.Step(InitialView(plan), Clock(1, 1.0, 3.0)).depth_source, DepthSource::kCurrentView);
}

}  // namespace
}  // namespace vsplan
