// The max–min planner on the public scenarios: certified plans
// on every scenario but the PBVS one, obstacle clearances at least the safe
// distances, checked against the true scene as well as the estimated one.

#include <gtest/gtest.h>

#include "scenario_planning.h"
#include "vsplan/core/certify/constraint_atoms.h"

namespace vsplan::api {
namespace {

using test_support::PlanScenario;
using Planned = test_support::PlannedScenario;

class MaxMinOnScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(MaxMinOnScenario, ReturnsACertifiedPlan) {
  const Planned planned = PlanScenario(GetParam());
  const Plan& plan = planned.run.plan;
  EXPECT_EQ(plan.status, PlanStatus::kCertified) << PlanStatusName(plan.status) << " " << plan.solver.status;
  ASSERT_TRUE(plan.path.has_value());
  EXPECT_TRUE(plan.certificate.certified);
  for (const ConstraintMinimum& m : plan.certificate.minima) EXPECT_GE(m.value, m.atom.required);
  // The plan ends exactly on the estimated desired pose.
  EXPECT_LT((plan.path->R_initial_camera(1.0) - planned.run.scene.R_initial_desired).norm(), 1e-12);
  EXPECT_LT((plan.path->t_initial_camera(1.0) - planned.run.scene.t_initial_desired).norm(), 1e-12);
  // The certificate's obstacle clearances, and the same path's clearance
  // measured on the obstacles directly.
  for (const ConstraintMinimum& m : plan.certificate.minima) {
    if (m.atom.kind != ConstraintKind::kObstacle) continue;
    const Eigen::Vector3d center = planned.scenario.constraints->obstacles->at(m.atom.index).center_m;
    double closest = 1e9;
    for (int i = 0; i <= 10000; ++i)
      closest = std::min(closest, (plan.path->t_initial_camera(i / 1e4) - center).norm());
    EXPECT_GE(closest, m.atom.required);
    RecordProperty("clearance_mm_" + std::to_string(m.atom.index), std::to_string(1000 * closest));
  }
  RecordProperty("iterations", plan.solver.iterations);
  RecordProperty("planning_ms", std::to_string(plan.planning_ms));
}

INSTANTIATE_TEST_SUITE_P(Public, MaxMinOnScenario,
                         ::testing::Values("pinhole-visibility", "pinhole-conundrum-170deg", "pinhole-dice-obstacle",
                                           "fisheye-translation-obstacle", "fisheye-rotation-obstacle"));

}  // namespace
}  // namespace vsplan::api
