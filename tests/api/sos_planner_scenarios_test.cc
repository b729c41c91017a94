// The SOS planner on the public scenarios ("sos certified on the
// pinhole ones"): each scenario's request is rendered, estimated and planned
// with PlanSos; the certificate is the planner-independent CertifyPath, and
// the obstacle clearance is measured again on the path directly.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "api_test_support.h"
#include "sos_planner.h"
#include "vsplan/api/plan_conversion.h"
#include "vsplan/api/scenario_codec.h"
#include "vsplan/core/certify/constraint_atoms.h"
#include "vsplan/core/estimation/pose_estimation.h"
#include "vsplan/core/planners/estimate_and_plan.h"
#include "vsplan/core/planners/plan_camera_motion.h"
#include "vsplan/core/scene/planning_scene.h"

namespace vsplan::api {
namespace {

// A Gram matrix may be this far below zero relative to its largest entry
// (CSDP stops at relative infeasibility and gap 1e-8).
constexpr double kGramEigenvalueTolerance = 1e-8;
// The identities are rebuilt from the returned path in double: a few
// roundings of O(1) coefficients.
constexpr double kResidualTolerance = 1e-6;

struct Prepared {
  Scenario scenario;
  PlanningScene scene;
  PlanConstraints constraints;
  PlannerOptions options;
};

Prepared Prepare(const std::string& name) {
  ApiResult<Scenario> scenario = ParseScenario(test_support::ReadTextFile(test_support::ScenarioPath(name)));
  EXPECT_TRUE(scenario.ok());
  if (!scenario.ok()) return {};
  Result<PlanRequest> request = RenderPlanRequest(scenario.value());
  EXPECT_TRUE(request.ok());
  if (!request.ok()) return {};
  const Result<RelativePoseEstimate> estimate = EstimateRelativePose(request->problem);
  EXPECT_TRUE(estimate.ok()) << (estimate.ok() ? "" : estimate.error().message);
  if (!estimate.ok()) return {};
  Prepared prepared{std::move(scenario).value(), MakePlanningScene(request->problem, estimate.value()),
                    ToPlanConstraints(request->constraints), ToPlannerOptions(request->planner)};
  prepared.options.method = PlannerMethod::kSos;
  return prepared;
}

double ClosestApproach(const CameraPath& path, const Eigen::Vector3d& center) {
  double closest = 1e300;
  for (int i = 0; i <= 10000; ++i) closest = std::min(closest, (path.t_initial_camera(i / 1e4) - center).norm());
  return closest;
}

class SosOnPinholeScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(SosOnPinholeScenario, ReturnsACertifiedPlanWithAValidSosCertificate) {
  const Prepared p = Prepare(GetParam());
  SosCertificate sos;
  const Result<Plan> plan = PlanSos(p.scene, p.constraints, p.options, &sos);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  EXPECT_EQ(plan->status, PlanStatus::kCertified) << PlanStatusName(plan->status) << " " << plan->solver.status;
  EXPECT_EQ(plan->method, PlannerMethod::kSos);
  EXPECT_EQ(plan->solver.name, "csdp");
  EXPECT_GT(plan->solver.iterations, 0);
  ASSERT_TRUE(plan->path.has_value());
  const CameraPath& path = *plan->path;
  EXPECT_EQ(path.rotation_degree(), 1);
  // The independent certificate, recomputed here.
  const PathCertificate certificate = CertifyPath(path, p.scene, BuildConstraintAtoms(p.scene, p.constraints));
  EXPECT_TRUE(certificate.certified);
  for (const ConstraintMinimum& m : certificate.minima) EXPECT_GE(m.value, m.atom.required);
  // The SOS certificate: margin >= 0, Gram matrices PSD, identities exact.
  EXPECT_GE(sos.margin, 0.0);
  for (const SosConstraintCertificate& c : sos.constraints) {
    const double scale =
        std::max({1.0, c.gram_0.cwiseAbs().maxCoeff(), c.gram_1.size() ? c.gram_1.cwiseAbs().maxCoeff() : 0.0});
    EXPECT_GE(c.min_eigenvalue, -kGramEigenvalueTolerance * scale) << "atom " << c.atom;
    EXPECT_LE(c.residual, kResidualTolerance * (1.0 + c.constraint.MaxAbsCoefficient())) << "atom " << c.atom;
  }
  ASSERT_TRUE(plan->sos_min_gram_eigenvalue && plan->sos_max_residual);
  EXPECT_EQ(*plan->sos_min_gram_eigenvalue, sos.min_gram_eigenvalue);
  EXPECT_EQ(*plan->sos_max_residual, sos.max_residual);
  // The path ends on the estimated desired pose.
  EXPECT_LT((path.R_initial_camera(1.0) - p.scene.R_initial_desired).norm(), 1e-12);
  EXPECT_LT((path.t_initial_camera(1.0) - p.scene.t_initial_desired).norm(), 1e-12);
  for (const ConstraintMinimum& m : certificate.minima) {
    if (m.atom.kind != ConstraintKind::kObstacle) continue;
    const double clearance = ClosestApproach(path, m.atom.vector_initial);
    EXPECT_GE(clearance, m.atom.required);
    RecordProperty("clearance_mm_" + std::to_string(m.atom.index), std::to_string(1000 * clearance));
  }
  RecordProperty("iterations", plan->solver.iterations);
  RecordProperty("solves", plan->solver.solves);
  RecordProperty("planning_ms", std::to_string(plan->planning_ms));
  RecordProperty("margin", std::to_string(sos.margin));
}

INSTANTIATE_TEST_SUITE_P(Public, SosOnPinholeScenario,
                         ::testing::Values("pinhole-visibility", "pinhole-conundrum-170deg", "pinhole-dice-obstacle"));

TEST(SosOnScenario, ConundrumIsAPureRotationHeldAtZeroTranslation) {
  const Prepared p = Prepare("pinhole-conundrum-170deg");
  ASSERT_TRUE(p.scene.bearing_only);
  const Result<Plan> plan = PlanSos(p.scene, p.constraints, p.options);
  ASSERT_TRUE(plan.ok());
  for (double w : {0.0, 0.25, 0.5, 0.75, 1.0}) EXPECT_EQ(plan->path->t_initial_camera(w).norm(), 0.0);
}

TEST(SosOnScenario, StraightLineBreaksWhatTheScenarioSaysAndSosRepairsIt) {
  for (const char* name : {"pinhole-visibility", "pinhole-dice-obstacle"}) {
    SCOPED_TRACE(name);
    Prepared p = Prepare(name);
    const CameraPath line(p.scene.R_initial_desired, p.scene.t_initial_desired, 1, 1);
    EXPECT_FALSE(CertifyPath(line, p.scene, BuildConstraintAtoms(p.scene, p.constraints)).certified);
    const Result<Plan> plan = PlanSos(p.scene, p.constraints, p.options);
    ASSERT_TRUE(plan.ok());
    EXPECT_TRUE(plan->certificate.certified);
  }
}

TEST(SosOnScenario, FisheyeIsRefused) {
  for (const char* name : {"fisheye-rotation-obstacle", "fisheye-translation-obstacle"}) {
    SCOPED_TRACE(name);
    const Prepared p = Prepare(name);
    const Result<Plan> plan = PlanCameraMotion(p.scene, p.constraints, p.options);
    ASSERT_FALSE(plan.ok());
    EXPECT_EQ(plan.error().code, ErrorCode::kMethodUnsupported);
  }
}

}  // namespace
}  // namespace vsplan::api
