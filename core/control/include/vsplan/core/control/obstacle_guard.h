#pragma once
// A keep-out sphere around every obstacle point for the camera centre,
// enforced on the commanded twist from the robot's own kinematics, whatever
// the vision says.
//
// A plan is certified in the estimated scene; a loop that tracks its image
// trajectory moves the true camera wherever the true scene shows those
// images, which is the planned path only as far as the estimate is right
// (a calibration error, a wrong homography decomposition). The obstacles,
// though, are given in metres in the initial camera frame, and a robot knows
// its camera pose in that frame from its joints. So the robot keeps
//   h(t) = |t - c|^2 - r^2 >= 0,   r = safe distance + buffer,
// as a control barrier function (Ames et al., "Control barrier functions:
// theory and applications", ECC 2019): the commanded twist must satisfy
//   dh/dt = 2 (t - c)^T R v >= -gamma h
// (t, R = T_initial_camera, v the camera-frame linear velocity), and when it
// does not, v is changed by the least amount that does: v += ((-gamma h - a^T v)
// / |a|^2) a with a = 2 R^T (t - c), one sphere after another. The angular
// velocity is never changed. Scaling the result by a factor in (0, 1]
// (saturation, camera_twist.h) keeps the condition, since -gamma h <= 0
// outside the sphere.
//
// With a held twist over a period dt the sphere is kept to second order in
// dt when gamma dt < 1; the buffer absorbs the rest.
//
// Thread-safety: pure functions.

#include <span>

#include "vsplan/core/control/camera_twist.h"
#include "vsplan/core/path/sampled_motion.h"
#include "vsplan/core/scene/plan_constraints.h"

namespace vsplan {

struct ObstacleGuardOptions {
  double rate_per_s = 5.0;  // gamma: approach slows with time constant 1 / gamma
  double buffer_m = 0.002;  // added to every safe distance
};

struct GuardedTwist {
  CameraTwist twist;
  bool modified = false;  // some sphere changed the linear velocity
};

// Precondition: options.rate_per_s > 0, buffer_m >= 0. A camera already
// inside a sphere is driven out at the rate gamma |h|.
GuardedTwist GuardTwist(const CameraTwist& twist, const MotionPose& T_initial_camera,
                        std::span<const Obstacle> obstacles, const ObstacleGuardOptions& options = {});

}  // namespace vsplan
