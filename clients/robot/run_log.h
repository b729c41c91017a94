#pragma once
// The --log file: one JSON object per control step, one per line, so that
// anyone can check a run against the truth independently
// (../shared/eval/check_robot.py does):
//
//   {"step": k, "time_s": loop time (s), "state": "tracking", "w": path parameter tracked,
//    "R": [3 rows], "t": [x, y, z]     the robot's camera pose in the initial camera frame
//                                       (the simulator: the true one), metres; absent
//                                       when the robot has no kinematics,
//    "pixels": [[u, v] | null, ...]    measured pixels by correspondence index (null: not measured),
//    "visible": [bool, ...],
//    "twist": {"linear_mps": [3], "angular_radps": [3]}   commanded, camera frame,
//    "error_rms_px", "usable_features", "depth_source", "saturation",
//    "guarded" (the kinematic obstacle guard changed the twist),
//    "execution_id"?}

#include <cstdint>
#include <fstream>
#include <optional>
#include <string>

#include "robot.h"
#include "vsplan/core/tracking/tracking_controller.h"

namespace vsplan::robot {

struct LogLine {
  std::int64_t step = 0;
  double time_s = 0.0;
  const FeatureFrame* frame = nullptr;
  const ControlStep* control = nullptr;
  std::optional<MotionPose> pose;
  std::string execution_id;
};

class RunLog {
 public:
  // nullopt when the file cannot be created.
  static std::optional<RunLog> Open(const std::string& path);
  void Write(const LogLine& line);
  // False once a write failed.
  bool ok() const { return static_cast<bool>(file_); }

 private:
  explicit RunLog(std::ofstream file) : file_(std::move(file)) {}
  std::ofstream file_;
};

}  // namespace vsplan::robot
