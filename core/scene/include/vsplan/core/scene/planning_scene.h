#pragma once
// What a planner plans from: the estimated relative pose and structure, the
// camera the user believes in, and the measured pixels.
// Frames: everything in the initial camera frame; the desired camera is at
// {R_initial_desired, t_initial_desired}.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "vsplan/core/base/result.h"
#include "vsplan/core/geometry/camera.h"
#include "vsplan/core/scene/plan_constraints.h"

namespace vsplan {

struct PlanningScene {
  UnifiedCamera camera{CameraIntrinsics{1, 1, 0, 0, 0, 0, 1, 1, 0}};
  Eigen::Matrix3d R_initial_desired = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_initial_desired = Eigen::Vector3d::Zero();  // metres when metric, else units of |t|
  // The planned features: the estimate's inliers, in correspondence order.
  // Estimated points in the initial camera frame (units of t), or unit
  // bearings when bearing_only.
  std::vector<Eigen::Vector3d> points_initial;
  std::vector<Eigen::Vector2d> pixels_initial;  // measured, px
  std::vector<Eigen::Vector2d> pixels_desired;  // measured, px
  std::vector<int> correspondence_index;        // index of each feature in the request
  // Chesi (28)'s correction of the image trajectory, per feature: measured
  // pixel minus the projection of the estimated point, at the initial and at
  // the desired pose (px). Added as (1 - w) a + w b, it makes the planned
  // image trajectory start and end exactly on the measured pixels.
  std::vector<Eigen::Vector2d> pixel_correction_initial;
  std::vector<Eigen::Vector2d> pixel_correction_desired;
  // A pure rotation: no depth is known, the translation is held at zero and
  // every constraint is evaluated on the bearings.
  bool bearing_only = false;
  bool metric = false;  // translations and points in metres
  // Normalization units of the margins (constraint_atoms.h): the median depth
  // of the features at the initial pose (units of t; 1 when bearing_only).
  double depth_scale = 1.0;
};

// Checks that the constraints can be planned on the scene: scale_required when
// obstacles, workspace limits or a minimum depth are asked without metric
// translation (the unit-norm translation of the essential matrix makes
// distances meaningless), invalid_constraint for a non-finite or negative
// value or a zero normal (naming the field).
std::optional<Error> ValidatePlanConstraints(const PlanningScene& scene, const PlanConstraints& constraints);

}  // namespace vsplan
