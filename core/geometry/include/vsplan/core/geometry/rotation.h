#pragma once
// Small SO(3) and unit-sphere helpers (radians).

#include <Eigen/Core>

namespace vsplan {

// [v]x, so that Skew(a) * b = a.cross(b).
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

// Rodrigues: exp([theta_u]x) for a rotation vector theta_u (rad).
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& rotation_vector);

// The rotation vector of R (rad), angle in [0, pi]; accurate near 0 and pi.
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R);

// The rotation nearest to M in the Frobenius norm (SVD, det forced to +1).
Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& M);

// An orthonormal basis (columns) of the plane orthogonal to the unit vector n.
Eigen::Matrix<double, 3, 2> TangentBasis(const Eigen::Vector3d& n);

}  // namespace vsplan
