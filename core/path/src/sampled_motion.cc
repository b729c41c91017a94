#include "vsplan/core/path/sampled_motion.h"

#include <algorithm>
#include <cmath>

#include "vsplan/core/base/result.h"
#include "vsplan/core/geometry/rotation.h"

namespace vsplan {

namespace {

// Below this angle |omega| tau the coefficients come from their Taylor series
// (through x^8: truncation < 1e-18), above it from the closed forms, whose
// cancellation then costs < 1e-14 relative.
constexpr double kSeriesAngle = 0.1;

// (1 - cos x) / x^2.
double CosineCoefficient(double x) {
  const double x2 = x * x;
  if (x < kSeriesAngle) return 0.5 - x2 * (1.0 / 24 - x2 * (1.0 / 720 - x2 * (1.0 / 40320 - x2 / 3628800)));
  const double s = std::sin(0.5 * x);
  return 2.0 * s * s / x2;
}

// (x - sin x) / x^3.
double SineCoefficient(double x) {
  const double x2 = x * x;
  if (x < kSeriesAngle) return 1.0 / 6 - x2 * (1.0 / 120 - x2 * (1.0 / 5040 - x2 * (1.0 / 362880 - x2 / 39916800)));
  return (x - std::sin(x)) / (x2 * x);
}

void CheckMotion(const SampledMotion& motion) {
  const size_t steps = motion.angular_velocity_camera_radps.size();
  VSPLAN_CHECK(steps >= 1 && motion.sample_period_s > 0.0);
  VSPLAN_CHECK(motion.linear_velocity_initial_mps.size() == steps);
  VSPLAN_CHECK(motion.R_initial_camera.size() == steps + 1 && motion.t_initial_camera.size() == steps + 1);
}

}  // namespace

Eigen::Matrix3d IntegratedRotation(const Eigen::Vector3d& angular_velocity_camera_radps, double duration_s) {
  const double tau = duration_s;
  const double x = angular_velocity_camera_radps.norm() * std::abs(tau);
  const Eigen::Matrix3d W = Skew(angular_velocity_camera_radps);
  return tau * Eigen::Matrix3d::Identity() + (tau * tau * CosineCoefficient(x)) * W +
         (tau * tau * tau * SineCoefficient(x)) * W * W;
}

Eigen::Matrix3d TranslationInputMatrix(const Eigen::Matrix3d& R_initial_camera_start,
                                       const Eigen::Vector3d& angular_velocity_camera_radps, double duration_s) {
  return R_initial_camera_start * IntegratedRotation(angular_velocity_camera_radps, duration_s);
}

Eigen::Vector3d LinearVelocityCamera(const SampledMotion& motion, int step) {
  return motion.R_initial_camera[step].transpose() * motion.linear_velocity_initial_mps[step];
}

MotionPose PoseInStep(const SampledMotion& motion, int step, double tau_s) {
  CheckMotion(motion);
  VSPLAN_CHECK(step >= 0 && step < StepCount(motion));
  const Eigen::Vector3d& omega = motion.angular_velocity_camera_radps[step];
  const Eigen::Matrix3d& R_k = motion.R_initial_camera[step];
  MotionPose pose;
  pose.R_initial_camera = R_k * ExpSO3(omega * tau_s);
  pose.t_initial_camera =
      motion.t_initial_camera[step] + R_k * (IntegratedRotation(omega, tau_s) * LinearVelocityCamera(motion, step));
  return pose;
}

MotionPose PoseAtTime(const SampledMotion& motion, double time_s) {
  CheckMotion(motion);
  const int steps = StepCount(motion);
  const int step = std::clamp(static_cast<int>(std::floor(time_s / motion.sample_period_s)), 0, steps - 1);
  return PoseInStep(motion, step, time_s - step * motion.sample_period_s);
}

}  // namespace vsplan
