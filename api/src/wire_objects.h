#pragma once
// Readers and writers of the wire objects that requests and scenarios share:
// camera, scale, constraints, planner (formats in request_codec.h). Internal
// to vsplan_api. Readers report through the Field's violations and return
// nullopt when anything in the object is wrong.

#include <optional>

#include "json_fields.h"
#include "vsplan/api/plan_request.h"
#include "vsplan/core/geometry/camera.h"

namespace vsplan::api::internal {

// camera_codec.cc. A pinhole has no "xi" (it is 0); a unified camera must give it.
std::optional<CameraIntrinsics> ReadCamera(const Field& field);
Json WriteCamera(const CameraIntrinsics& camera);

// request_codec.cc. {"distance_m": d}, 0 < d <= kMaxMetricLengthM metres.
std::optional<double> ReadScale(const Field& field);
Json WriteScale(double distance_m);

// plan_options_codec.cc.
std::optional<PlanConstraintsSpec> ReadPlanConstraints(const Field& field);
Json WritePlanConstraints(const PlanConstraintsSpec& constraints);
std::optional<PlannerSpec> ReadPlanner(const Field& field);
Json WritePlanner(const PlannerSpec& planner);

}  // namespace vsplan::api::internal
