#pragma once
// The depths of the interaction matrix (Shen–Chesi (44)) and the current
// camera pose they are taken at.
//
//   z_j = alpha e3^T R_c^T (h_j - t_c),
//
// with h_j the planned (estimated) points in the initial camera frame, {R_c,
// t_c} = T_initial_camera the current camera pose in that frame (in the
// plan's length unit) and alpha the metres per unit of that length (1 on a
// metric plan; Shen–Chesi's "distance between the initial and the desired
// camera poses" when the plan's translation has unit norm). The paper writes
// R_c (h_j - t_c); a point of the initial frame is R_c^T (h_j - t_c) in the
// current camera frame, which is what is meant.
//
// The current pose comes from the current view: RefineCameraPose is a
// Gauss–Newton PnP refinement on the virtual-plane reprojection error of the
// h_j, warm-started from a prior (the previous control step's pose). Its
// Jacobian is the interaction matrix (interaction_matrix.h).
//
// Thread-safety: pure functions.

#include <Eigen/Core>
#include <optional>
#include <span>

#include "vsplan/core/path/sampled_motion.h"

namespace vsplan {

// Shen–Chesi (44), in metres when metres_per_unit converts the plan's unit.
double FeatureDepth(const MotionPose& pose, const Eigen::Vector3d& point_initial, double metres_per_unit);

struct PoseRefinementOptions {
  int max_iterations = 10;
  // Stop when the update is below this (rad, and plan units relative to the
  // points' distance).
  double step_tolerance = 1e-10;
  // False for structure known only as bearings (a pure rotation): the
  // translation is held at the prior's.
  bool estimate_translation = true;
};

struct PoseRefinement {
  MotionPose pose;            // T_initial_camera
  double rms_residual = 0.0;  // virtual-plane reprojection RMS at `pose` (dimensionless, per coordinate)
  int iterations = 0;
};

// nullopt when too few points constrain the pose (fewer than 3 for rotation
// and translation, 2 for rotation only), when a point falls behind the camera
// (depth <= 0) during the iterations, or when the normal equations are
// singular. Precondition (checked): points_initial and observed_virtual have
// the same size.
std::optional<PoseRefinement> RefineCameraPose(std::span<const Eigen::Vector3d> points_initial,
                                               std::span<const Eigen::Vector2d> observed_virtual,
                                               const MotionPose& prior, const PoseRefinementOptions& options = {});

}  // namespace vsplan
