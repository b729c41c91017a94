#pragma once
// The wire's optional constraint and planner fields (plan_request.h) as core's
// PlanConstraints and PlannerOptions, absent fields taking core's defaults.

#include <optional>

#include "vsplan/api/plan_request.h"
#include "vsplan/core/planners/plan.h"
#include "vsplan/core/scene/plan_constraints.h"

namespace vsplan::api {

PlanConstraints ToPlanConstraints(const std::optional<PlanConstraintsSpec>& spec);
PlannerOptions ToPlannerOptions(const std::optional<PlannerSpec>& spec);

}  // namespace vsplan::api
