#include "vsplan/core/control/camera_twist.h"

#include <algorithm>

#include "vsplan/core/base/result.h"

namespace vsplan {

double SaturationFactor(const CameraTwist& twist, const TwistLimits& limits) {
  VSPLAN_CHECK(limits.max_linear_mps > 0.0 && limits.max_angular_radps > 0.0);
  const double linear = twist.linear_camera_mps.norm();
  const double angular = twist.angular_camera_radps.norm();
  double factor = 1.0;
  if (linear > limits.max_linear_mps) factor = std::min(factor, limits.max_linear_mps / linear);
  if (angular > limits.max_angular_radps) factor = std::min(factor, limits.max_angular_radps / angular);
  return factor;
}

CameraTwist SaturateTwist(const CameraTwist& twist, const TwistLimits& limits) {
  const double factor = SaturationFactor(twist, limits);
  return {factor * twist.linear_camera_mps, factor * twist.angular_camera_radps};
}

}  // namespace vsplan
