#pragma once
// A plan's JSON (plan_codec.h) read back as what a robot tracks (core
// TrackedPlan, tracked_plan.h): `vsplan-robot --plan PLAN.json`.
//
// Read: "camera" (the intrinsics planned with), "metric", "estimate"
// ("points_initial", "inliers", "has_depth"), "trajectory" (the polynomial
// "coefficients", or the PBVS "motion" whose poses are integrated back from
// its held twists, sampled_motion.h) and "image_trajectories" (the planned
// features' correspondence indices; their first and last pixels are the
// measured ones, from which the Chesi (28) corrections are recovered as
// pixel minus projection at w = 0 and w = 1), "constraints" "obstacles" (for
// the robot's kinematic guard). Other members are ignored, so
// that a robot accepts plans with fields added later.
//
// The result is checked against the plan's own "samples": a trajectory that
// does not pass through them (to 1e-9 of the translation scale, 1e-9 rad) is
// refused with invalid_value at /trajectory/samples.

#include <nlohmann/json_fwd.hpp>
#include <string_view>

#include "vsplan/api/json_error.h"
#include "vsplan/core/tracking/tracked_plan.h"

namespace vsplan::api {

// metres_per_unit is the alpha of Shen–Chesi (44) for a plan that is not
// metric (ignored, 1, for a metric plan).
ApiResult<TrackedPlan> DecodeTrackedPlan(const nlohmann::json& plan, double metres_per_unit = 1.0);
ApiResult<TrackedPlan> ParseTrackedPlan(std::string_view text, double metres_per_unit = 1.0);

}  // namespace vsplan::api
