#pragma once
// Joint refinement of rotation, translation and structure by minimizing the
// reprojection error in pixels in both views (Shen–Chesi (13)–(22)).
//
// Where the paper is loose: Shen–Chesi (19) sums the errors on the virtual
// plane, scaled by K, with the perspective projection. The noise lives in the
// real pixels, and the lift to the virtual plane stretches it anisotropically
// and by up to orders of magnitude near the rim of a fisheye image, so (19) is
// not the maximum-likelihood problem for a unified camera. We minimize the
// squared pixel errors of the real lens (the unified model (2)) instead; for a
// pinhole both coincide. Rotation is updated on SO(3) (R <- R Exp(delta)),
// which has no singularity, in place of (14)'s quaternion or Cayley vector;
// the unit translation of (22) is kept on the sphere by a tangent update.
//
// Levenberg–Marquardt with the Schur complement on the points (Triggs et al.
// 2000 §6.1): each iteration costs O(number of points).

#include <Eigen/Core>
#include <vector>

#include "levenberg_marquardt.h"
#include "vsplan/core/geometry/camera.h"

namespace vsplan {

enum class TranslationModel {
  kZero,      // pure rotation: t = 0 and points are directions (no depth)
  kUnitNorm,  // up to scale: |t| = 1 (essential matrix); a known distance
              // fixes the scale after refinement
  kPlanar,    // |t| = 1 and every point on the plane w^T p = 1 (homography):
              // a plane is a critical surface of the general two-view model
              // (a one-parameter family of poses explains it exactly), so a
              // planar target is refined on its plane, 8 + 2n parameters
};

struct TwoViewState {
  Eigen::Matrix3d R_initial_desired = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_initial_desired = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points_initial;  // for kZero: unit directions
  // kPlanar: the plane w^T p = 1 in the initial frame (w = n / d, units of 1/t).
  Eigen::Vector3d plane_initial = Eigen::Vector3d::Zero();
};

struct TwoViewObservations {
  const UnifiedCamera* camera = nullptr;
  const std::vector<Eigen::Vector2d>* pixels_initial = nullptr;
  const std::vector<Eigen::Vector2d>* pixels_desired = nullptr;
  std::vector<int> indices;  // the correspondences that take part (inliers)
};

struct RefinementSummary {
  int iterations = 0;
  double initial_cost_px2 = 0.0;  // sum of squared pixel residuals, both views
  double final_cost_px2 = 0.0;
};

// Reprojection residuals of point j (pixels): (initial u, v, desired u, v),
// +inf when the point cannot be projected in a view.
Eigen::Vector4d TwoViewResidual(const UnifiedCamera& camera, const Eigen::Matrix3d& R_initial_desired,
                                const Eigen::Vector3d& t_initial_desired, const Eigen::Vector3d& point_initial,
                                const Eigen::Vector2d& pixel_initial, const Eigen::Vector2d& pixel_desired);

// Jacobian of TwoViewResidual with respect to (delta_theta, t, point) where
// R <- R Exp(delta_theta): a 4x9 matrix (columns 0-2 rotation, 3-5
// translation, 6-8 point). False when the point cannot be projected.
bool TwoViewResidualJacobian(const UnifiedCamera& camera, const Eigen::Matrix3d& R_initial_desired,
                             const Eigen::Vector3d& t_initial_desired, const Eigen::Vector3d& point_initial,
                             Eigen::Matrix<double, 4, 9>* jacobian);

// Both refinements take no step past `deadline` (levenberg_marquardt.h).
RefinementSummary RefineTwoView(const TwoViewObservations& observations, TranslationModel translation_model,
                                int max_iterations, TwoViewState* state,
                                const internal::Deadline& deadline = std::nullopt);

// Pose-only refinement against a known model: minimize the initial-view pixel
// error of p_initial = R m + t over (R, t) for model points m (desired frame).
RefinementSummary RefinePoseToModel(const UnifiedCamera& camera, const std::vector<Eigen::Vector2d>& pixels_initial,
                                    const std::vector<Eigen::Vector3d>& model_desired, const std::vector<int>& indices,
                                    int max_iterations, Eigen::Matrix3d* R_initial_desired,
                                    Eigen::Vector3d* t_initial_desired,
                                    const internal::Deadline& deadline = std::nullopt);

}  // namespace vsplan
