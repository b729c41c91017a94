#pragma once
// A plan sampled at evenly spaced w for output: the camera pose
// T_initial_camera(w), and for every planned feature its image trajectory (the
// estimated point through the estimated camera, Shen–Chesi (39), plus Chesi
// (28)'s correction, so it starts and ends on the measured pixels) and the
// same trajectory lifted to the virtual plane (Shen–Chesi (40)).
//
// Thread-safety: pure functions.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "vsplan/core/planners/plan.h"
#include "vsplan/core/scene/planning_scene.h"

namespace vsplan {

struct PoseSample {
  double w = 0.0;
  Eigen::Matrix3d R_initial_camera = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_initial_camera = Eigen::Vector3d::Zero();
};

struct PlanSamples {
  std::vector<PoseSample> poses;  // count samples, w = k / (count - 1)
  // [feature][sample]; nullopt where the point does not project (or, for the
  // virtual plane, is not in front of the camera).
  std::vector<std::vector<std::optional<Eigen::Vector2d>>> pixels;
  std::vector<std::vector<std::optional<Eigen::Vector2d>>> virtual_points;
};

// The pose of the plan at w in [0, 1]: the polynomial path, or the sampled
// motion at time w * duration. Precondition: the plan has a path or a motion.
PoseSample PlannedPose(const Plan& plan, double w);

// Precondition: count >= 2.
PlanSamples SamplePlan(const Plan& plan, const PlanningScene& scene, int count);

}  // namespace vsplan
