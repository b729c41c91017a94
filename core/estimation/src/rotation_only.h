#pragma once
// Pure rotation between the views (no parallax): f_initial = R f_desired, the
// infinite homography of a calibrated camera is R itself.

#include <Eigen/Core>
#include <vector>

#include "two_view_geometry.h"

namespace vsplan {

// Least-squares rotation (Kabsch / Wahba) on `indices` (>= 2).
Eigen::Matrix3d FitRotation(const std::vector<BearingPair>& pairs, const std::vector<int>& indices);

// Transfer error as a distance in the joint image space (pixels):
// angle(f_initial, R f_desired) times the RMS of the two views' px/rad
// scales, divided by sqrt(2).
double RotationTransferErrorPx(const Eigen::Matrix3d& R_initial_desired, const BearingPair& pair);

}  // namespace vsplan
