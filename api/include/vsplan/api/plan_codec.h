#pragma once
// The wire form of a plan, what `vsplan plan` prints and the
// service returns. Frames: poses are T_initial_camera(w), the camera at path
// parameter w in the initial camera frame (x right, y down, z forward);
// lengths in metres when "metric" is true, else in units of |t_initial_desired|.
//
//   {
//     "status": "certified" | "infeasible" | "solver_failed" | "time_limit" | "ambiguous",
//     "certified": bool,                 every constraint holds for every w in [0, 1] and the
//                                        estimate is not ambiguous
//     "features": {"given", "kept", "rejected": [i, ...]},   correspondences given, planned,
//                                        and rejected as outliers (not planned)
//     "method": "maxmin" | "sos" | "pbvs",
//     "metric": bool,
//     "camera": {...},                   the intrinsics planned with (request format)
//     "constraints": {...},              as planned: image_margin_px, min_depth_m?, obstacles,
//                                        workspace (unit normals), speed limits?
//     "estimate": {...},                 as `vsplan estimate` (estimate_codec.h)
//     "trajectory": {
//       "parametrization": "polynomial" | "sampled_motion",
//       "coefficients"?: {               polynomial: lowest degree first
//         "rotation_degree", "translation_degree",
//         "rotation": [[r1, r2, r3, r4], ...],     Euler parameters, vector part first (Chesi (21))
//         "translation": [[x, y, z], ...]},
//       "motion"?: {"sample_period_s", "linear_velocity_initial_mps": [[...]],
//                   "angular_velocity_camera_radps": [[...]]},   pbvs: held on each step
//       "samples": [{"w", "R": [3 rows], "t": [3]}, ...]         N samples, w = k / (N - 1)
//     },
//     "image_trajectories": [{"point": i, "pixels": [[u, v] | null, ...]}, ...],   aligned with samples
//     "virtual_trajectories": [{"point": i, "points": [[x, y] | null, ...]}, ...],  virtual plane (Shen–Chesi (40))
//     "margins": {kind: {"value", "lower_bound", "required", "slack", "w", "index", "side"?}},
//         kind in image_px, depth_m, dead_zone_px, obstacle_m, workspace_m:
//         the atom of the kind with the smallest certified slack; lower_bound
//         is the certified lower bound of its minimum over [0, 1] (null when
//         none exists, e.g. a feature behind the camera somewhere), value the
//         smallest value found, reached at w (lower_bound <= min <= value);
//         index is the point (image, depth, dead zone; correspondence index),
//         the obstacle or the half-space; slack = (lower_bound - required) /
//         reference (null with lower_bound)
//     "certificate": {"certified", "method": "bernstein_interval_proof" | "lipschitz_subdivision",
//                     "atoms": n, "binding": {kind, index, w, value, lower_bound, required, slack} | null,
//                     "sos"?: {"min_gram_eigenvalue", "max_residual"}},
//     "solver": {"name", "status", "iterations", "solves"},
//     "timings_ms": {"estimation", "planning", "certification"}
//   }
//
// Numbers are written with full double precision.

#include <nlohmann/json_fwd.hpp>

#include "vsplan/core/planners/estimate_and_plan.h"

namespace vsplan::api {

inline constexpr int kDefaultPlanSamples = 101;
inline constexpr int kMaxPlanSamples = 100000;

// The "features" member: what the plan keeps of the correspondences given.
nlohmann::json EncodeFeatureCounts(const PlanningRun& run);

// Precondition: 2 <= samples <= kMaxPlanSamples.
nlohmann::json EncodePlan(const PlanningRun& run, int samples = kDefaultPlanSamples);

}  // namespace vsplan::api
