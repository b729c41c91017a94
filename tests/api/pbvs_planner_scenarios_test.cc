// The PBVS planner on the public scenario of Wang–Thunberg–Hu §V
// (tests/data/scenarios/pbvs-wang-known-target.json): the request a user
// would send (noisy pixels, the known target), PnP, the planning scene, the
// plan; then Wang's Algorithm 1 in closed loop with a simulated camera.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "api_test_support.h"
#include "pbvs_planner.h"
#include "vsplan/api/plan_conversion.h"
#include "vsplan/api/scenario_codec.h"
#include "vsplan/core/estimation/pose_estimation.h"
#include "vsplan/core/geometry/rotation.h"
#include "vsplan/core/path/sampled_motion.h"
#include "vsplan/core/planners/estimate_and_plan.h"
#include "vsplan/core/planners/plan_camera_motion.h"
#include "vsplan/core/scene/planning_scene.h"
#include "vsplan/core/sim/synthetic_scene.h"

namespace vsplan::api {
namespace {

constexpr int kDenseSamples = 10000;
// Speed bounds hold to rounding (the interior-point iterates are strictly
// inside the box).
constexpr double kSpeedTolerance = 1e-9;

struct Prepared {
  Scenario scenario;
  RelativePoseEstimate estimate;
  PlanningScene scene;
  PlanConstraints constraints;
  PlannerOptions options;
};

Prepared Prepare() {
  ApiResult<Scenario> scenario =
      ParseScenario(test_support::ReadTextFile(test_support::ScenarioPath("pbvs-wang-known-target")));
  EXPECT_TRUE(scenario.ok());
  if (!scenario.ok()) return {};
  const Result<PlanRequest> request = RenderPlanRequest(scenario.value());
  EXPECT_TRUE(request.ok());
  if (!request.ok()) return {};
  const Result<RelativePoseEstimate> estimate = EstimateRelativePose(request->problem);
  EXPECT_TRUE(estimate.ok()) << (estimate.ok() ? "" : estimate.error().message);
  if (!estimate.ok()) return {};
  return {std::move(scenario).value(), estimate.value(), MakePlanningScene(request->problem, estimate.value()),
          ToPlanConstraints(request->constraints), ToPlannerOptions(request->planner)};
}

// The smallest distance of any feature's corrected pixel to the image border
// (px) over 10^4 instants of the exact held-twist motion.
double DenseImageMargin(const SampledMotion& motion, const PlanningScene& scene) {
  const CameraIntrinsics& k = scene.camera.intrinsics();
  double margin = std::numeric_limits<double>::infinity();
  for (int j = 0; j <= kDenseSamples; ++j) {
    const double w = static_cast<double>(j) / kDenseSamples;
    const MotionPose pose = PoseAtTime(motion, w * MotionDuration(motion));
    for (int i = 0; i < static_cast<int>(scene.points_initial.size()); ++i) {
      const std::optional<Eigen::Vector2d> pixel =
          CorrectedPixel(scene, i, pose.R_initial_camera, pose.t_initial_camera, w);
      if (!pixel) return -std::numeric_limits<double>::infinity();
      margin = std::min({margin, pixel->x(), pixel->y(), k.width - 1.0 - pixel->x(), k.height - 1.0 - pixel->y()});
    }
  }
  return margin;
}

void ExpectSpeedBoundsHold(const SampledMotion& motion, const PlanConstraints& constraints) {
  for (int k = 0; k < StepCount(motion); ++k) {
    EXPECT_LE(LinearVelocityCamera(motion, k).cwiseAbs().maxCoeff(),
              *constraints.max_linear_speed_mps * (1.0 + kSpeedTolerance))
        << "step " << k;
    EXPECT_LE(motion.angular_velocity_camera_radps[k].cwiseAbs().maxCoeff(),
              *constraints.max_angular_speed_radps * (1.0 + kSpeedTolerance))
        << "step " << k;
  }
}

TEST(PbvsOnWangScenario, TheRequestIsMetricAndAsPublished) {
  const Prepared p = Prepare();
  EXPECT_EQ(p.estimate.method, EstimationMethod::kPnp);
  EXPECT_TRUE(p.scene.metric);
  EXPECT_EQ(p.options.method, PlannerMethod::kPbvs);
  EXPECT_EQ(p.options.sample_period_s, 0.02);
  EXPECT_EQ(p.options.horizon_steps, 50);
  ASSERT_TRUE(p.constraints.max_linear_speed_mps && p.constraints.max_angular_speed_radps);
  // Wang §V's initial error, (t, theta u) in the desired frame: t = (30, 30, 30) cm,
  // theta = 0.9773 rad (the true pose; the estimate is within noise of it).
  const Eigen::Matrix3d& R_true = p.scenario.scene.R_initial_desired;
  const Eigen::Vector3d t_desired_initial = -R_true.transpose() * p.scenario.scene.t_initial_desired_m;
  EXPECT_LT((t_desired_initial - Eigen::Vector3d(0.3, 0.3, 0.3)).norm(), 1e-6);
  EXPECT_NEAR(LogSO3(R_true).norm(), 0.9773, 1e-4);
}

TEST(PbvsOnWangScenario, CertifiedPlanEndsAtTheDesiredPoseWithinTheBounds) {
  const Prepared p = Prepare();
  const Result<Plan> plan = PlanPbvs(p.scene, p.constraints, p.options);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  EXPECT_EQ(plan->status, PlanStatus::kCertified) << PlanStatusName(plan->status) << " " << plan->solver.status;
  EXPECT_TRUE(plan->certificate.certified);
  for (const ConstraintMinimum& m : plan->certificate.minima) EXPECT_GE(m.value, m.atom.required);
  ASSERT_TRUE(plan->motion.has_value());
  const SampledMotion& motion = *plan->motion;
  ASSERT_EQ(StepCount(motion), 50);
  // The last sample and the held-twist motion at N Ts both end on the
  // estimate's desired pose.
  EXPECT_LT((motion.R_initial_camera.back() - p.scene.R_initial_desired).norm(), 1e-9);
  EXPECT_LT((motion.t_initial_camera.back() - p.scene.t_initial_desired).norm(), 1e-9);
  const MotionPose end = PoseAtTime(motion, MotionDuration(motion));
  EXPECT_LT((end.R_initial_camera - p.scene.R_initial_desired).norm(), 1e-9);
  EXPECT_LT((end.t_initial_camera - p.scene.t_initial_desired).norm(), 1e-9);
  ExpectSpeedBoundsHold(motion, p.constraints);
  // Every feature stays in the image with the margin for all t, checked
  // densely on the exact motion, not on the certificate.
  const double dense_margin = DenseImageMargin(motion, p.scene);
  EXPECT_GE(dense_margin, p.constraints.image_margin_px);
  const std::optional<ConstraintMinimum> image = plan->certificate.SmallestOfKind(ConstraintKind::kImage);
  ASSERT_TRUE(image.has_value());
  EXPECT_LE(image->value, dense_margin + 1e-9);
  EXPECT_GE(image->value, dense_margin - 1e-3);
  // The target is planar: the plane-side condition (Wang (16), corrected) is
  // certified too, as the last workspace atom.
  ASSERT_TRUE(TargetPlaneHalfSpace(p.scene).has_value());
  EXPECT_EQ(plan->certificate.minima.back().atom.kind, ConstraintKind::kWorkspace);
}

// Wang's Algorithm 1 in closed loop: plan, apply the first step to a camera
// that moves exactly under the commanded twist from the TRUE initial pose,
// measure its pose relative to the target (truthfully: T_desired_camera from
// the true desired pose), re-plan from that measurement over the remaining
// horizon. The first plan's goal comes from a noisy estimate; the feedback
// makes the camera converge to the true desired pose all the same.
TEST(PbvsOnWangScenario, RecedingHorizonConvergesToTheTrueDesiredPose) {
  const Prepared p = Prepare();
  const Eigen::Matrix3d& R_initial_desired_true = p.scenario.scene.R_initial_desired;
  const Eigen::Vector3d& t_initial_desired_true = p.scenario.scene.t_initial_desired_m;
  // The estimate is off by the noise: the open-loop plan would end there.
  const double open_loop_error = (p.scene.t_initial_desired - t_initial_desired_true).norm();
  EXPECT_GT(open_loop_error, 1e-5);
  Eigen::Matrix3d R_true = Eigen::Matrix3d::Identity();  // T_initial_camera of the real camera
  Eigen::Vector3d t_true = Eigen::Vector3d::Zero();
  const double Ts = p.options.sample_period_s;
  for (int k = 0; k < p.options.horizon_steps; ++k) {
    // Measurement: T_desired_camera, expressed through the estimated goal.
    const Eigen::Matrix3d R_desired_camera = R_initial_desired_true.transpose() * R_true;
    const Eigen::Vector3d t_desired_camera = R_initial_desired_true.transpose() * (t_true - t_initial_desired_true);
    const Eigen::Matrix3d R_measured = p.scene.R_initial_desired * R_desired_camera;
    const Eigen::Vector3d t_measured = p.scene.R_initial_desired * t_desired_camera + p.scene.t_initial_desired;
    PlannerOptions options = p.options;
    options.horizon_steps = p.options.horizon_steps - k;
    const Result<Plan> plan = PlanPbvsFrom(p.scene, p.constraints, options, R_measured, t_measured);
    ASSERT_TRUE(plan.ok()) << plan.error().message;
    ASSERT_TRUE(plan->motion.has_value());
    EXPECT_EQ(plan->status, PlanStatus::kCertified) << "k = " << k << " " << plan->solver.status;
    // Apply the first held twist to the real camera (Wang (20)–(23)).
    const SampledMotion& motion = *plan->motion;
    const Eigen::Vector3d omega = motion.angular_velocity_camera_radps[0];
    const Eigen::Vector3d v_camera = LinearVelocityCamera(motion, 0);
    t_true += TranslationInputMatrix(R_true, omega, Ts) * v_camera;
    R_true = R_true * ExpSO3(omega * Ts);
  }
  EXPECT_LT((R_true - R_initial_desired_true).norm(), 1e-9);
  EXPECT_LT((t_true - t_initial_desired_true).norm(), 1e-9);
}

TEST(PbvsOnWangScenario, PlanningTimeMedianAndIterations) {
  const Prepared p = Prepare();
  std::vector<double> total_ms, planning_ms, certification_ms;
  Plan last;
  for (int run = 0; run < 51; ++run) {
    const auto start = std::chrono::steady_clock::now();
    const Result<Plan> plan = PlanPbvs(p.scene, p.constraints, p.options);
    total_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    ASSERT_TRUE(plan.ok());
    planning_ms.push_back(plan->planning_ms);
    certification_ms.push_back(plan->certification_ms);
    last = plan.value();
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  RecordProperty("median_ms", std::to_string(median(total_ms)));
  RecordProperty("median_planning_ms", std::to_string(median(planning_ms)));
  RecordProperty("median_certification_ms", std::to_string(median(certification_ms)));
  RecordProperty("iterations", last.solver.iterations);
  RecordProperty("solves", last.solver.solves);
  EXPECT_LT(median(total_ms), 20.0);  // the target for N = 50
}

TEST(PbvsOnWangScenario, WithoutTheTargetModelPbvsIsUnsupported) {
  ApiResult<Scenario> parsed =
      ParseScenario(test_support::ReadTextFile(test_support::ScenarioPath("pbvs-wang-known-target")));
  ASSERT_TRUE(parsed.ok());
  Scenario scenario = std::move(parsed).value();
  scenario.scene.with_target_model = false;  // two-view estimate: translation up to scale
  const Result<PlanRequest> request = RenderPlanRequest(scenario);
  ASSERT_TRUE(request.ok());
  const Result<RelativePoseEstimate> estimate = EstimateRelativePose(request->problem);
  ASSERT_TRUE(estimate.ok()) << estimate.error().message;
  ASSERT_FALSE(estimate->metric);
  const Result<Plan> plan =
      PlanCameraMotion(MakePlanningScene(request->problem, estimate.value()), ToPlanConstraints(request->constraints),
                       ToPlannerOptions(request->planner));
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.error().code, ErrorCode::kMethodUnsupported);
}

}  // namespace
}  // namespace vsplan::api
