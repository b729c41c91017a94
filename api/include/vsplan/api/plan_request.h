#pragma once
// The body of a planning request as plain structs: what the user observed (an
// EstimationProblem) plus what the plan must respect and how to plan it.
// Constraint and planner options are kept here as the wire gives them, every
// field optional (absent = the planner's default); plan_conversion.h turns
// them into core's PlanConstraints and PlannerOptions. Frame: the initial camera frame (x right, y down, z forward), as
// everywhere in a plan.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "vsplan/core/estimation/pose_estimation.h"
#include "vsplan/core/planners/plan.h"

namespace vsplan::api {

// A sphere the camera centre must stay out of.
struct ObstacleSpec {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();  // metres, initial camera frame
  double safe_distance_m = 0.0;                        // metres, > 0
};

// A half-space the camera centre must stay in: normal . t >= offset_m (Chesi (31)).
struct WorkspaceHalfSpaceSpec {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // initial camera frame, nonzero (any length)
  double offset_m = 0.0;                              // metres
};

struct PlanConstraintsSpec {
  std::optional<double> image_margin_px;  // pixels from the image border, >= 0
  std::optional<double> min_depth_m;      // metres along the optical axis, >= 0
  std::optional<std::vector<ObstacleSpec>> obstacles;
  std::optional<std::vector<WorkspaceHalfSpaceSpec>> workspace;
  std::optional<double> max_linear_speed_mps;     // metres per second, > 0
  std::optional<double> max_angular_speed_radps;  // radians per second, > 0
};

// Core's enums, in wire order: "maxmin", "sos", "pbvs"; "feasible", "max_margin".
using PlannerMethod = vsplan::PlannerMethod;
using PlannerObjective = vsplan::PlannerObjective;

struct PlannerSpec {
  std::optional<PlannerMethod> method;
  std::optional<int> rotation_degree;     // polynomial degree of the rotation path, 1..4
  std::optional<int> translation_degree;  // polynomial degree of the translation path, 1..4
  std::optional<PlannerObjective> objective;
  std::optional<double> time_limit_ms;    // milliseconds, > 0
  std::optional<double> sample_period_s;  // seconds, > 0 (PBVS/MPC)
  std::optional<int> horizon_steps;       // 1..1000 (PBVS/MPC)
};

struct PlanRequest {
  EstimationProblem problem;
  std::optional<PlanConstraintsSpec> constraints;  // absent on the wire = nullopt
  std::optional<PlannerSpec> planner;              // absent on the wire = nullopt
};

}  // namespace vsplan::api
