#pragma once
// The request body (the HTTP API takes exactly this) and its codec.
//
//   {
//     "camera": {"model": "pinhole" | "unified", "fx", "fy", "cx", "cy",   pixels
//                "skew"?, "xi" (unified only, >= 0), "width", "height",    pixels, integers
//                "dead_zone_radius_px"?},
//     "correspondences": [{"initial": [u, v], "desired": [u, v]}, ...],    pixels
//     "target_model"?: [[x, y, z], ...],   metres, desired camera frame, correspondence order
//     "scale"?: {"distance_m": d},         metres between the two camera centres, > 0
//     "constraints"?: {"image_margin_px", "min_depth_m",
//                      "obstacles": [{"center_m": [3], "safe_distance_m"}],
//                      "workspace": [{"normal": [3], "offset_m"}],
//                      "max_linear_speed_mps", "max_angular_speed_radps"},
//     "planner"?: {"method": "maxmin" | "sos" | "pbvs", "rotation_degree", "translation_degree",
//                  "objective": "feasible" | "max_margin", "time_limit_ms",
//                  "sample_period_s", "horizon_steps"}
//   }
//
// Field ranges are documented in plan_request.h. Unknown fields are rejected
// at every level. After the field checks the decoder runs core
// ValidateEstimationProblem and reports its error with ErrorCodeName(code).

#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <string_view>

#include "vsplan/api/json_error.h"
#include "vsplan/api/plan_request.h"

namespace vsplan::api {

// The sizes a request may have: beyond them it is refused (out_of_range at
// the array) before its elements are read. A plan's cost grows with the
// correspondences: about 17 kB of plan each, and one maxmin iteration of
// ~0.1-0.2 s at 128, the granularity of its time limit; no visual-servoing
// target needs more (a 9x6 checkerboard has 54 corners). Obstacles and
// half-spaces add one constraint each.
inline constexpr std::size_t kMaxCorrespondences = 128;
inline constexpr std::size_t kMaxObstacles = 64;
inline constexpr std::size_t kMaxWorkspaceHalfSpaces = 64;

// Parses and decodes a request body; invalid_json when `text` is not JSON.
// Metric values (scale.distance_m, target_model coordinates, obstacle
// centres and safe distances, min_depth_m) are bounded by
// kMaxMetricLengthM (planning_scene.h), out_of_range beyond.

ApiResult<PlanRequest> ParsePlanRequest(std::string_view text);

// Decodes an already parsed request body.
ApiResult<PlanRequest> DecodePlanRequest(const nlohmann::json& body);

// The request body of `request`. The camera model is "pinhole" when xi == 0,
// else "unified"; skew is written only when nonzero and dead_zone_radius_px
// only when positive. DecodePlanRequest(EncodePlanRequest(r)) reproduces r.
nlohmann::json EncodePlanRequest(const PlanRequest& request);

}  // namespace vsplan::api
