#include "rotation_only.h"

#include <cmath>

#include "vsplan/core/geometry/rotation.h"

namespace vsplan {

Eigen::Matrix3d FitRotation(const std::vector<BearingPair>& pairs, const std::vector<int>& indices) {
  Eigen::Matrix3d correlation = Eigen::Matrix3d::Zero();
  for (int index : indices) correlation += pairs[index].initial * pairs[index].desired.transpose();
  return NearestRotation(correlation);
}

double RotationTransferErrorPx(const Eigen::Matrix3d& R_initial_desired, const BearingPair& pair) {
  const double scale = std::sqrt(0.5 * (pair.pixels_per_radian_initial * pair.pixels_per_radian_initial +
                                        pair.pixels_per_radian_desired * pair.pixels_per_radian_desired));
  // The transfer error carries the noise of both views; divided by sqrt(2) it
  // is a distance in the joint image space (4-D), like the Sampson error.
  return AngleBetween(pair.initial, R_initial_desired * pair.desired) * scale / std::sqrt(2.0);
}

}  // namespace vsplan
