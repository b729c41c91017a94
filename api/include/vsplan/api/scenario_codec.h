#pragma once
// Scenario files (see the scenarios README): a synthetic scene with its ground
// truth, plus the constraints and planner a user would send with it.
//
//   {
//     "name", "description"?,
//     "camera_true": camera as in request_codec.h,
//     "camera_estimate"?: camera (absent = camera_true),
//     "points_initial_m": [[x, y, z], ...],      metres, initial camera frame
//     "T_initial_desired": {"R": [3 rows of 3], "t_m": [3]},   desired camera in the initial frame
//     "noise_px": {"distribution": "none" | "uniform" | "gaussian",
//                  "magnitude"? (px, >= 0, half-width or sigma), "seed"? (integer >= 0)},
//     "scale"?: {"distance_m"},
//     "with_target_model"?: bool,
//     "constraints"?, "planner"?: as in request_codec.h,
//     "straight_line_breaks"?: {"image", "depth", "obstacle"}: bools
//   }
//
// R must be a rotation: |R^T R - I| <= 1e-6 entrywise and det R > 0.

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "vsplan/api/json_error.h"
#include "vsplan/api/plan_request.h"
#include "vsplan/core/base/result.h"
#include "vsplan/core/sim/synthetic_scene.h"

namespace vsplan::api {

// Which true constraints the straight path (slerp rotation, linear
// translation) breaks.
struct StraightLineBreaks {
  bool image = false;
  bool depth = false;
  bool obstacle = false;
};

struct Scenario {
  std::string name;
  std::string description;
  SyntheticScene scene;
  std::optional<PlanConstraintsSpec> constraints;
  std::optional<PlannerSpec> planner;
  std::optional<StraightLineBreaks> straight_line_breaks;
};

// Parses and decodes a scenario file's text; invalid_json when it is not JSON.
ApiResult<Scenario> ParseScenario(std::string_view text);

// Decodes an already parsed scenario.
ApiResult<Scenario> DecodeScenario(const nlohmann::json& document);

// The request a user would send for the scenario: core
// RenderEstimationProblem(scenario.scene) (noisy pixels from camera_true,
// intrinsics from camera_estimate, target model and scale when the user has
// them) with the scenario's constraints and planner. Fails with core's error
// when the truth cannot be seen.
Result<PlanRequest> RenderPlanRequest(const Scenario& scenario);

}  // namespace vsplan::api
