#pragma once
// What a planned camera path must respect for every w in [0, 1].
// Frame: the initial camera frame (x right, y down, z forward); the camera
// centre along the path is t(w) = t_initial_camera(w).

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace vsplan {

// A point the camera centre must keep away from: |t(w) - center| >= safe
// distance (Shen–Chesi (26)–(28)); several describe one obstacle.
struct Obstacle {
  Eigen::Vector3d center_initial_m = Eigen::Vector3d::Zero();  // metres
  double safe_distance_m = 0.0;                                // metres, > 0
};

// A half-space the camera centre must stay in: normal^T t(w) >= offset
// (Chesi (31)). The normal is stored with unit length, so the margin is a
// distance in metres.
struct WorkspaceHalfSpace {
  Eigen::Vector3d normal_initial = Eigen::Vector3d::UnitZ();  // unit
  double offset_m = 0.0;                                      // metres
};

struct PlanConstraints {
  // Every feature stays this far inside the pixel-centre rectangle
  // [0, width - 1] x [0, height - 1] (pixels, >= 0).
  double image_margin_px = 0.0;
  // Every feature stays at least this far in front of the camera along the
  // optical axis (metres; needs metric structure). Absent: depth > 0 only.
  std::optional<double> min_depth_m;
  std::vector<Obstacle> obstacles;
  std::vector<WorkspaceHalfSpace> workspace;
  // Speed limits of the robot (the PBVS planner's bounds, Wang (5)–(6); the
  // polynomial planners report the time scaling they imply).
  std::optional<double> max_linear_speed_mps;
  std::optional<double> max_angular_speed_radps;
};

}  // namespace vsplan
