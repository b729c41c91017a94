#pragma once
// The interaction matrix of point features on the virtual plane, and its
// pseudo-inverse applied to a vector.
//
// A camera-frame point P = (X, Y, Z) seen by a camera moving with the twist
// (v, omega) (camera_twist.h) moves as dP/dt = -v - omega x P, so its
// perspective projection m = (x, y) = (X / Z, Y / Z) moves as
// dm/dt = L(m, Z) (v, omega) with (Chaumette & Hutchinson, "Visual servo
// control I", IEEE RAM 2006, (11)):
//
//   L = [ -1/Z    0    x/Z    x y      -(1 + x^2)    y ]
//       [   0   -1/Z   y/Z   1 + y^2     -x y       -x ]
//
// The virtual-plane point of Shen–Chesi (3)–(6), (40) is exactly this
// perspective projection, whatever the lens (pinhole or unified model), so
// the same matrix is the image Jacobian of Shen–Chesi (43) on virtual-plane
// features. Z is the depth along the optical axis of Shen–Chesi (44), in the
// length unit of v (metres for a twist in m/s).
//
// L is also the derivative of m under a right perturbation of the camera pose
// T_initial_camera <- T_initial_camera exp(delta), delta = (dv, domega) in
// the camera frame, which pose refinement (camera_pose_refinement.h) uses.
//
// Thread-safety: pure functions.

#include <Eigen/Core>
#include <span>

#include "vsplan/core/control/camera_twist.h"

namespace vsplan {

using InteractionRows = Eigen::Matrix<double, 2, 6>;

// The two rows of one point. Precondition: depth != 0 (callers pass > 0).
InteractionRows PointInteractionMatrix(const Eigen::Vector2d& virtual_point, double depth);

// L^+ r for the stacked interaction matrix L (2n x 6) of the points at their
// depths and r stacked the same way (two entries per point): the
// least-squares solution of L x = r of least norm (Chaumette & Hutchinson
// (5)). Computed from the normal equations L^T L x = L^T r (LDLT, without
// forming L) when they are well conditioned (reciprocal condition number
// above kNormalEquationsMinRcond), otherwise from the singular value
// decomposition of L with singular values below kPseudoInverseThreshold times
// the largest treated as zero (ViSP's vpMatrix::pseudoInverse default).
// Precondition (checked): the three spans have the same size.
Vector6d SolveInteraction(std::span<const Eigen::Vector2d> virtual_points, std::span<const double> depths,
                          std::span<const Eigen::Vector2d> rhs);

// The same with the angular columns of L only (3 x 3 normal equations): the
// rotation-only least-squares solution, whose columns do not depend on the
// depths (none are passed). SVD of the 2n x 3 block when ill-conditioned.
Eigen::Vector3d SolveInteractionRotation(std::span<const Eigen::Vector2d> virtual_points,
                                         std::span<const Eigen::Vector2d> rhs);

// rcond(L^T L) = 1e-8 is cond(L) = 1e4: normal equations then lose at most
// 8 of 16 digits, far below any feature noise.
inline constexpr double kNormalEquationsMinRcond = 1e-8;
inline constexpr double kPseudoInverseThreshold = 1e-6;

}  // namespace vsplan
