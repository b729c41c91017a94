#pragma once
// The wire form of a relative pose estimate (core RelativePoseEstimate).
// Frames as in pose_estimation.h: p_initial = R_initial_desired p_desired + t_initial_desired.
//
//   {
//     "method": "essential" | "homography" | "pure_rotation" | "pnp" (EstimationMethodName),
//     "R_initial_desired": [3 rows of 3],
//     "t_initial_desired": [3],           unit norm when scale is "unit", metres when "metric"
//     "scale": "unit" | "metric",
//     "has_depth": bool,                  false for a pure rotation (points are then bearings)
//     "points_initial": [[x, y, z], ...], units of t, initial camera frame
//     "inliers": [bool, ...],
//     "num_inliers": int,
//     "reprojection_rms_px": {"initial", "desired"},          after refinement, pixels
//     "linear_reprojection_rms_px": {"initial", "desired"},   before refinement, pixels
//     "refinement_iterations": int,
//     "ambiguous": bool,
//     "alternative"?: {"R_initial_desired", "t_initial_desired"}   homography's other solution
//   }
//
// Numbers are written with full double precision.

#include <nlohmann/json_fwd.hpp>

#include "vsplan/core/estimation/pose_estimation.h"

namespace vsplan::api {

nlohmann::json EncodeEstimate(const RelativePoseEstimate& estimate);

}  // namespace vsplan::api
