#pragma once
// A public scenario planned as a user would have it planned: the request
// rendered from the scenario (noise, believed intrinsics), estimated and
// planned by `method`. Failures show as test failures and an empty run.

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "api_test_support.h"
#include "vsplan/api/plan_conversion.h"
#include "vsplan/api/scenario_codec.h"
#include "vsplan/core/planners/estimate_and_plan.h"

namespace vsplan::api::test_support {

struct PlannedScenario {
  Scenario scenario;
  PlanningRun run;
};

inline PlannedScenario PlanScenario(const std::string& name, PlannerMethod method = PlannerMethod::kMaxMin) {
  ApiResult<Scenario> scenario = ParseScenario(ReadTextFile(ScenarioPath(name)));
  EXPECT_TRUE(scenario.ok());
  if (!scenario.ok()) return {};
  Result<PlanRequest> request = RenderPlanRequest(scenario.value());
  EXPECT_TRUE(request.ok());
  if (!request.ok()) return {std::move(scenario).value(), PlanningRun{}};
  PlannerOptions options = ToPlannerOptions(request->planner);
  options.method = method;
  Result<PlanningRun> run = EstimateAndPlan(request->problem, ToPlanConstraints(request->constraints), options);
  EXPECT_TRUE(run.ok()) << (run.ok() ? "" : run.error().message);
  return {std::move(scenario).value(), run.ok() ? std::move(run).value() : PlanningRun{}};
}

}  // namespace vsplan::api::test_support
