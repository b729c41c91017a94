#include "vsplan/core/control/obstacle_guard.h"

#include "vsplan/core/base/result.h"

namespace vsplan {

GuardedTwist GuardTwist(const CameraTwist& twist, const MotionPose& T_initial_camera,
                        std::span<const Obstacle> obstacles, const ObstacleGuardOptions& options) {
  VSPLAN_CHECK(options.rate_per_s > 0.0 && options.buffer_m >= 0.0);
  GuardedTwist guarded{twist, false};
  Eigen::Vector3d& v = guarded.twist.linear_camera_mps;
  for (const Obstacle& obstacle : obstacles) {
    const Eigen::Vector3d offset = T_initial_camera.t_initial_camera - obstacle.center_initial_m;
    const double radius = obstacle.safe_distance_m + options.buffer_m;
    const double h = offset.squaredNorm() - radius * radius;
    const Eigen::Vector3d a = 2.0 * T_initial_camera.R_initial_camera.transpose() * offset;  // dh/dt = a^T v
    const double required = -options.rate_per_s * h;
    const double a_squared = a.squaredNorm();
    if (a.dot(v) >= required || !(a_squared > 0.0)) continue;
    v += ((required - a.dot(v)) / a_squared) * a;
    guarded.modified = true;
  }
  return guarded;
}

}  // namespace vsplan
