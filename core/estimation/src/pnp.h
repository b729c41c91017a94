#pragma once
// Pose from a known target (perspective-n-point): p_initial = R m + t for the
// model points m given in the desired camera frame, so the PnP pose of the
// initial view is directly (R_initial_desired, t_initial_desired), metric.
// Solved on the virtual plane (Shen–Chesi (3)–(6)), where the unified camera
// is a pinhole with K = I, through OpenCV; points whose initial ray has
// Z <= 0 cannot be used there and are left to the pixel-space refinement.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "two_view_geometry.h"
#include "vsplan/core/geometry/camera.h"

namespace vsplan {

// Up to four P3P solutions from three correspondences (Gao et al. 2003).
std::vector<RelativePose> SolveP3p(const std::vector<Eigen::Vector2d>& virtual_initial,
                                   const std::vector<Eigen::Vector3d>& model_desired, const std::vector<int>& indices);

// EPnP (Lepetit et al. 2009) for a general model, IPPE (Collins & Bartoli
// 2014) for a planar one, on `indices` (>= 4).
std::optional<RelativePose> SolvePnp(const std::vector<Eigen::Vector2d>& virtual_initial,
                                     const std::vector<Eigen::Vector3d>& model_desired, const std::vector<int>& indices,
                                     bool planar_model);

// Initial-view pixel error of one model point, +inf when not projectable.
double PnpReprojectionErrorPx(const UnifiedCamera& camera, const RelativePose& pose,
                              const Eigen::Vector3d& model_point_desired, const Eigen::Vector2d& pixel_initial);

// True when the points lie on a plane to `relative_tolerance` of their extent.
bool IsPlanar(const std::vector<Eigen::Vector3d>& points, double relative_tolerance);

}  // namespace vsplan
