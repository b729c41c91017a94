// The next plan revision of an execution (core/closedloop/next_revision.h)
// on seeded planar scenes whose two views leave both homography
// decompositions (planar_hypotheses.h, the ambiguity built with OpenCV):
// revision 1 is the probe, certified under every hypothesis; the view at the
// probe's end (rendered from the truth with the true camera, the motion as
// exact kinematics) settles the true one, and the plan from the probe pose
// ends at the true desired camera and is certified; a replan from a moving
// start leaves at the robot's velocity.

#include "vsplan/core/closedloop/next_revision.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <optional>

#include "planar_hypotheses.h"
#include "vsplan/core/geometry/rotation.h"

namespace vsplan {
namespace {

using probe_test::ProbeTestScene;

double DegreesBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return LogSO3(a.transpose() * b).norm() * 180.0 / M_PI;
}

// The view of the true scene from the camera at T_start_view, through the
// true lens.
LoopView TrueView(const SyntheticScene& truth, const Eigen::Isometry3d& T_start_view) {
  const UnifiedCamera camera(truth.camera_true);
  LoopView view;
  view.T_start_view = T_start_view;
  for (const Eigen::Vector3d& p_start : truth.points_initial_m)
    view.pixels.push_back(camera.Project(T_start_view.inverse() * p_start));
  return view;
}

NextRevisionInput InputOf(const ProbeTestScene& scene) {
  NextRevisionInput input;
  input.problem = scene.hypotheses.problem;
  input.constraints = scene.constraints;
  input.planner.time_limit_ms = 20000.0;
  input.probe.pixel_sigma_px = 0.5;
  return input;
}

// The first revision of a scene when it is a probe.
std::optional<NextRevision> FirstProbe(const NextRevisionInput& input) {
  Result<NextRevision> first = PlanNextRevision(input);
  if (!first.ok() || first->kind != RevisionKind::kProbe) return std::nullopt;
  return std::move(first).value();
}

// Where a probe ends, in the frame of the camera it began at.
Eigen::Isometry3d ProbeEndPose(const ProbePlan& probe) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = probe.R_start_probe;
  T.translation() = probe.t_start_probe;
  return T;
}

TEST(PlanNextRevision, AnAmbiguousPlaneIsProbedSettledAndPlannedFromTheProbe) {
  int probed = 0, settled = 0;
  for (const ProbeTestScene& scene : probe_test::ProbeTestScenes(8)) {
    SCOPED_TRACE("seed " + std::to_string(scene.seed));
    const SyntheticScene& truth = scene.hypotheses.truth;
    NextRevisionInput input = InputOf(scene);
    const Result<NextRevision> first = PlanNextRevision(input);
    if (!first.ok()) {
      // Only a probe that cannot separate the hypotheses may be refused.
      EXPECT_EQ(first.error().code, ErrorCode::kProbeNotSeparating) << first.error().message;
      continue;
    }
    if (first->kind != RevisionKind::kProbe) continue;  // the estimator settled it from two views
    ++probed;
    ASSERT_TRUE(first->probe.has_value());
    EXPECT_EQ(first->run.plan.method, PlannerMethod::kProbe);
    EXPECT_EQ(first->run.plan.status, PlanStatus::kCertified);
    for (const PathCertificate& certificate : first->probe->certificates) EXPECT_TRUE(certificate.certified);

    // The robot at the probe's end, its kinematics exact.
    const Eigen::Isometry3d T_start_probe = ProbeEndPose(*first->probe);
    input.views = {TrueView(truth, T_start_probe)};
    const Result<NextRevision> second = PlanNextRevision(input);
    ASSERT_TRUE(second.ok()) << second.error().message;
    ASSERT_TRUE(second->belief.has_value());
    EXPECT_TRUE(second->belief->separated) << second->belief->reason;
    EXPECT_EQ(second->kind, RevisionKind::kPlan);
    EXPECT_TRUE(second->T_start_initial.isApprox(T_start_probe, 1e-12));
    // The belief is the truth (exact pixels, exact motion), not the other
    // decomposition.
    EXPECT_LT(DegreesBetween(second->belief->R_start_desired, truth.R_initial_desired), 0.1);
    EXPECT_LT((second->belief->t_start_desired - truth.t_initial_desired_m).norm(),
              1e-3 * truth.t_initial_desired_m.norm());
    // The plan from the probe pose ends at the true desired camera.
    const Eigen::Matrix3d R_start_end = T_start_probe.linear() * second->run.scene.R_initial_desired;
    const Eigen::Vector3d t_start_end = T_start_probe * second->run.scene.t_initial_desired;
    EXPECT_LT(DegreesBetween(R_start_end, truth.R_initial_desired), 0.1);
    EXPECT_LT((t_start_end - truth.t_initial_desired_m).norm(), 1e-3 * truth.t_initial_desired_m.norm());
    // Every feature of the request is named as the request names it.
    EXPECT_EQ(second->run.estimate.points_initial.size(), truth.points_initial_m.size());
    if (second->run.plan.status == PlanStatus::kCertified) ++settled;
  }
  // The probe tests' scenes: most are probed; each probe end settles them.
  std::printf("%d of 8 scenes probed, %d settled and certified from the probe pose\n", probed, settled);
  EXPECT_GE(probed, 5);
  EXPECT_EQ(settled, probed);
}

// The target moved 30 mm (a conveyor at 1 cm/s over a 3 s probe) while the
// robot probed: the kinematics report the camera in the world, the probe's
// view sees the moved target. A still target does not fit those views; with
// the request's distance the translating model settles the hypotheses on the
// kinematic rotation, finds the target's offset, and plans from the probe
// pose to the desired camera of the target where it now is.
TEST(PlanNextRevision, ATargetThatMovedDuringTheProbeIsSettledWithTheStatedDistance) {
  const Eigen::Vector3d offset_m(0.018, 0.024, 0.0);
  int probed = 0, settled = 0, refused_unscaled = 0, translating = 0;
  for (const ProbeTestScene& scene : probe_test::ProbeTestScenes(8)) {
    SCOPED_TRACE("seed " + std::to_string(scene.seed));
    NextRevisionInput input = InputOf(scene);
    const std::optional<NextRevision> first = FirstProbe(input);
    if (!first) continue;
    ++probed;
    const SyntheticScene& truth = scene.hypotheses.truth;
    const Eigen::Isometry3d T_start_probe = ProbeEndPose(*first->probe);
    Eigen::Isometry3d T_target_probe = T_start_probe;  // relative to the target where it began
    T_target_probe.translation() -= offset_m;
    LoopView view = TrueView(truth, T_target_probe);
    view.T_start_view = T_start_probe;
    input.views = {view};
    // Without a stated distance nothing fixes a translating target's scale:
    // the still target's verdict stands, and mostly it does not fit (an
    // offset along the probe's own translation is a scale error no view
    // refutes).
    input.problem.camera_distance_m.reset();
    const Result<NextRevision> unscaled = PlanNextRevision(input);
    if (!unscaled.ok()) {
      ++refused_unscaled;
      EXPECT_EQ(unscaled.error().code, ErrorCode::kProbeNotSeparating);
    } else {
      EXPECT_FALSE(unscaled->belief->target_translates);
    }

    input.problem.camera_distance_m = truth.t_initial_desired_m.norm();
    const Result<NextRevision> second = PlanNextRevision(input);
    ASSERT_TRUE(second.ok()) << second.error().message;
    ASSERT_TRUE(second->belief.has_value());
    EXPECT_TRUE(second->belief->separated) << second->belief->reason;
    if (second->run.plan.status == PlanStatus::kCertified) ++settled;
    if (!second->belief->target_translates) {
      // A still target that fits these views (a plane by few points absorbs
      // the offset): what the views cannot tell apart.
      std::printf("seed %llu: a still target fits, %.2f deg from the truth\n",
                  static_cast<unsigned long long>(scene.seed),
                  DegreesBetween(second->belief->R_start_desired, truth.R_initial_desired));
      continue;
    }
    ++translating;
    EXPECT_LT((second->belief->views.front().target_offset_m - offset_m).norm(), 1e-3);
    ASSERT_TRUE(second->belief->views.front().target_offset_sigma_m.has_value());
    // Relative to the target where it began: the truth.
    EXPECT_LT(DegreesBetween(second->belief->R_start_desired, truth.R_initial_desired), 0.1);
    EXPECT_LT((second->belief->t_start_desired - truth.t_initial_desired_m).norm(),
              1e-3 * truth.t_initial_desired_m.norm());
    // The plan ends at the desired camera of the moved target.
    const Eigen::Vector3d t_start_end = T_start_probe * second->run.scene.t_initial_desired;
    EXPECT_LT((t_start_end - (truth.t_initial_desired_m + offset_m)).norm(), 1e-3 * truth.t_initial_desired_m.norm());
  }
  std::printf(
      "a target moved during the probe: %d of 8 scenes probed, %d settled and certified, %d of them as a "
      "translating target; %d refused without a distance\n",
      probed, settled, translating, refused_unscaled);
  EXPECT_GE(probed, 5);
  EXPECT_GE(2 * refused_unscaled, probed);
  EXPECT_EQ(settled, probed);
  EXPECT_GT(2 * translating, probed);
}

// A probe that ended too close to the start (3 mm: the robot stopped short)
// leaves both minima. With a probe left, the next revision is a second
// probe from that view, certified under both minima in its frame; the view
// at its end, refined with the first, settles the truth.
TEST(PlanNextRevision, AProbeThatDidNotSeparateIsFollowedByASecondOne) {
  int probed = 0, settled = 0;
  for (const ProbeTestScene& scene : probe_test::ProbeTestScenes(8)) {
    SCOPED_TRACE("seed " + std::to_string(scene.seed));
    NextRevisionInput input = InputOf(scene);
    const std::optional<NextRevision> first = FirstProbe(input);
    if (!first) continue;
    const SyntheticScene& truth = scene.hypotheses.truth;
    Eigen::Isometry3d T_start_short = Eigen::Isometry3d::Identity();
    T_start_short.translation() = 0.003 * first->probe->t_start_probe.normalized();
    input.views = {TrueView(truth, T_start_short)};
    // No probe left: refused, as before.
    const Result<NextRevision> refused = PlanNextRevision(input);
    if (refused.ok()) continue;  // 3 mm was enough here
    EXPECT_EQ(refused.error().code, ErrorCode::kProbeNotSeparating);
    ++probed;
    input.probes_left = 1;
    const Result<NextRevision> second = PlanNextRevision(input);
    ASSERT_TRUE(second.ok()) << second.error().message;
    ASSERT_EQ(second->kind, RevisionKind::kProbe);
    ASSERT_TRUE(second->probe.has_value());
    EXPECT_TRUE(second->T_start_initial.isApprox(T_start_short, 1e-12));
    EXPECT_GE(second->probe->certificates.size(), 2u);
    for (const PathCertificate& certificate : second->probe->certificates) EXPECT_TRUE(certificate.certified);
    // The robot at the second probe's end (the probe is in the frame of the
    // camera it began at).
    const Eigen::Isometry3d T_start_end = T_start_short * ProbeEndPose(*second->probe);
    input.views.push_back(TrueView(truth, T_start_end));
    input.probes_left = 0;
    const Result<NextRevision> third = PlanNextRevision(input);
    ASSERT_TRUE(third.ok()) << third.error().message;
    EXPECT_EQ(third->kind, RevisionKind::kPlan);
    ASSERT_TRUE(third->belief.has_value());
    EXPECT_LT(DegreesBetween(third->belief->R_start_desired, truth.R_initial_desired), 0.1);
    EXPECT_LT((third->belief->t_start_desired - truth.t_initial_desired_m).norm(),
              1e-3 * truth.t_initial_desired_m.norm());
    if (third->run.plan.status == PlanStatus::kCertified) ++settled;
  }
  std::printf("a probe that stopped 3 mm from the start: %d scenes left open, %d settled by a second probe\n", probed,
              settled);
  EXPECT_GE(probed, 3);
  EXPECT_EQ(settled, probed);
}

TEST(PlanNextRevision, AReplanFromAMovingStartLeavesAtTheRobotsVelocity) {
  // The first of the probe tests' scenes that is probed.
  std::optional<ProbeTestScene> scene;
  std::optional<NextRevision> probe;
  for (ProbeTestScene& candidate : probe_test::ProbeTestScenes(8)) {
    probe = FirstProbe(InputOf(candidate));
    if (!probe) continue;
    scene = std::move(candidate);
    break;
  }
  ASSERT_TRUE(scene && probe);
  const SyntheticScene& truth = scene->hypotheses.truth;
  NextRevisionInput input = InputOf(*scene);
  const Eigen::Isometry3d T_start_probe = ProbeEndPose(*probe->probe);
  input.views = {TrueView(truth, T_start_probe)};
  const Result<NextRevision> settled = PlanNextRevision(input);
  ASSERT_TRUE(settled.ok() && settled->belief);

  // A replan a fifth of the way from the probe pose to the desired one,
  // moving at 2 cm/s along that way and turning at 1 deg/s.
  Eigen::Isometry3d T_start_now = T_start_probe;
  T_start_now.translation() += 0.2 * (truth.t_initial_desired_m - T_start_probe.translation());
  const Eigen::Vector3d way_camera =
      T_start_now.linear().transpose() * (truth.t_initial_desired_m - T_start_now.translation()).normalized();
  const InitialRate velocity{0.02 * way_camera, Eigen::Vector3d(0.0, 0.0, M_PI / 180.0), 0.5};
  input.views.push_back(TrueView(truth, T_start_now));
  input.belief = settled->belief;
  input.start = RevisionStart{T_start_now, TrueView(truth, T_start_now).pixels, velocity};
  const Result<NextRevision> replan = PlanNextRevision(input);
  ASSERT_TRUE(replan.ok()) << replan.error().message;
  EXPECT_EQ(replan->run.plan.status, PlanStatus::kCertified);
  EXPECT_TRUE(replan->T_start_initial.isApprox(T_start_now, 1e-12));
  EXPECT_EQ(replan->run.options.method, PlannerMethod::kMaxMin);
  ASSERT_TRUE(replan->run.plan.path.has_value());
  // d/dt of the path at w = 0 is its d/dw times lambda1 (Shen–Chesi (42)).
  const CameraPath& path = *replan->run.plan.path;
  const Eigen::Vector3d linear_camera = path.TranslationDerivative(0.0) * velocity.lambda1_per_s;
  const Eigen::Vector3d angular_camera = path.AngularRateCamera(0.0) * velocity.lambda1_per_s;
  EXPECT_LT((linear_camera - velocity.linear_velocity_camera_mps).norm(), 1e-6);
  EXPECT_LT((angular_camera - velocity.angular_velocity_camera_radps).norm(), 1e-6);
}

}  // namespace
}  // namespace vsplan
