#pragma once
// The robot adapter: what vsplan-robot's control loop needs of a robot and
// its camera, so that a real robot plugs in without touching the loop. One
// implementation here, the simulator (simulated_robot.h).

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "vsplan/core/control/camera_twist.h"
#include "vsplan/core/path/sampled_motion.h"

namespace vsplan::robot {

// One camera exposure: the pixels of every feature, indexed by the feature's
// correspondence index in the plan request (nullopt: not measured this time,
// e.g. out of the image), and when the exposure was taken.
struct FeatureFrame {
  double time_s = 0.0;  // on the loop clock (loop_clock.h)
  std::vector<std::optional<Eigen::Vector2d>> pixels;
};

class Robot {
 public:
  virtual ~Robot() = default;
  // The latest exposure.
  virtual FeatureFrame ReadFeatures() = 0;
  // Commands the camera twist (camera frame, m/s and rad/s), held until the
  // next command.
  virtual void SendTwist(const CameraTwist& twist_camera) = 0;
  // Zero twist now.
  virtual void Stop() = 0;
  // The camera pose in the initial camera frame from the robot's own
  // kinematics, when it has them (the simulator: the truth), for the log.
  virtual std::optional<MotionPose> CameraPose() const = 0;
};

}  // namespace vsplan::robot
