#pragma once
// The revision job of vsplan-server's planning workers as JSON: what the
// service knows of an execution (the request, the robot's views with their
// kinematic poses, where the next revision begins, the belief resolved so
// far) in, and what a revision is (its kind, its frame, the belief after it,
// the probe) out, beside the revision's plan (plan_codec.h). Internal to the
// server (service/planning/worker_protocol.h) and the execution records of
// the public API (api/openapi.yaml, Execution), which show the summaries.
//
//   job:    {"request": <the POST /v1/plans body>,
//            "views": [<view>, ...],
//            "start"?: {"R_start_camera": [3 rows], "t_start_camera_m": [3],
//                       "pixels": [[u, v] | null, ...],
//                       "velocity"?: {"linear_camera_mps": [3], "angular_camera_radps": [3],
//                                     "lambda1_per_s": l}},
//            "belief"?: <belief>,
//            "probes_left"?: n}          (at a probe's end: further probes allowed, 0-10)
//   view:   {"pixels": [[u, v] | null, ...], "R_start_view": [3 rows], "t_start_view_m": [3]}
//   belief: {"R_start_desired": [3 rows], "t_start_desired_m": [3], "metric": b,
//            "points_start_m": [[x, y, z], ...], "inliers": [b, ...],
//            "metres_per_unit": s | null, "rotation_sigma_deg": r | null,
//            "translation_sigma_m": t | null, "rms_px": e,
//            "target_translates"?: b, "target_offset_m"?: [3] | null,
//            "target_offset_sigma_m"?: s | null,
//            "hypothesis": {"R_initial_desired", "t_initial_desired", "points_initial",
//                           "cost", "prior_cost", "rms_px", "plane"?: {"normal", "distance"}}}
//   revision summary: {"kind": "plan" | "probe", "R_start_initial": [3 rows],
//            "t_start_initial_m": [3], "belief"?: <belief>,
//            "probe"?: {"hypotheses": n, "separation_px": d, "separation_sigmas": s,
//                       "translation": t, "rotation_deg": a,
//                       "R_start_probe": [3 rows], "t_start_probe": [3]}}
// Pixels are by correspondence index of the request; frames and units as in
// next_revision.h (start frame, metres).

#include <nlohmann/json_fwd.hpp>

#include "vsplan/api/json_error.h"
#include "vsplan/core/closedloop/next_revision.h"

namespace vsplan::api {

nlohmann::json EncodeViewPixels(const ViewPixels& pixels);
nlohmann::json EncodeLoopView(const LoopView& view);
nlohmann::json EncodeRevisionStart(const RevisionStart& start);
nlohmann::json EncodeBelief(const KnownMotionEstimate& belief);

// The job, its request decoded as POST /v1/plans decodes it (every field
// named), the rest checked for shape and finiteness (invalid_value at the
// member).
ApiResult<NextRevisionInput> DecodeRevisionJob(const nlohmann::json& job);

nlohmann::json EncodeRevisionSummary(const NextRevision& revision);

}  // namespace vsplan::api
