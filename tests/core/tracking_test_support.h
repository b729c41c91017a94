#pragma once
// Synthetic tracked plans whose scene is known exactly (the estimate equals
// the truth), for the tracking tests.

#include <Eigen/Core>
#include <numbers>
#include <vector>

#include "vsplan/core/geometry/rotation.h"
#include "vsplan/core/tracking/tracked_plan.h"

namespace vsplan::testing_support {

// Nine points around (0, 0, 1) m, not coplanar.
inline std::vector<Eigen::Vector3d> NinePoints() {
  std::vector<Eigen::Vector3d> points;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) points.emplace_back(0.12 * i, 0.1 * j, 1.0 + 0.05 * ((i + j + 3) % 3 - 1));
  return points;
}

inline CameraIntrinsics PinholeCamera() {
  return CameraIntrinsics{600.0, 600.0, 319.5, 239.5, 0.0, 0.0, 640, 480, 0.0};
}
// Shen–Chesi's fisheye (45), xi = 1.2910.
inline CameraIntrinsics FisheyeCamera() {
  return CameraIntrinsics{296.9365, 298.4197, 316.8076, 254.9012, 0.0, 1.2910, 659, 432, 0.0};
}

// The desired camera 0.3 m away, turned 20 degrees, and a bent path of degree
// 2 between (free coefficients chosen to leave the straight line).
inline TrackedPlan BentPathPlan(const CameraIntrinsics& camera, bool with_corrections = false) {
  TrackedPlan plan;
  PlanningScene& scene = plan.scene;
  scene.camera = UnifiedCamera(camera);
  scene.R_initial_desired = ExpSO3(Eigen::Vector3d(0.1, -0.25, 0.2).normalized() * (20.0 * std::numbers::pi / 180.0));
  scene.t_initial_desired = Eigen::Vector3d(0.15, -0.1, 0.22);
  scene.metric = true;
  scene.points_initial = NinePoints();
  for (std::size_t j = 0; j < scene.points_initial.size(); ++j) {
    scene.correspondence_index.push_back(static_cast<int>(j));
    const double sign = (j % 2 == 0) ? 1.0 : -1.0;
    scene.pixel_correction_initial.push_back(with_corrections ? Eigen::Vector2d(0.4 * sign, -0.3)
                                                              : Eigen::Vector2d::Zero());
    scene.pixel_correction_desired.push_back(with_corrections ? Eigen::Vector2d(-0.2, 0.5 * sign)
                                                              : Eigen::Vector2d::Zero());
  }
  plan.path = CameraPath(scene.R_initial_desired, scene.t_initial_desired, 2, 2,
                         {Eigen::Vector4d(0.02, -0.03, 0.05, 0.01)}, {Eigen::Vector3d(0.05, 0.04, 0.02)});
  return plan;
}

}  // namespace vsplan::testing_support
