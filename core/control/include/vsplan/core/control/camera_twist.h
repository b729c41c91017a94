#pragma once
// The velocity command of an eye-in-hand camera: its twist expressed in the
// camera frame (x right, y down, z forward; ViSP's vpRobot::CAMERA_FRAME, the
// v_c of Chaumette & Hutchinson, "Visual servo control I", IEEE RAM 2006):
// the linear velocity of the optical centre and the angular velocity, both in
// camera-frame coordinates. Stacked as (vx, vy, vz, wx, wy, wz), the column
// order of the interaction matrix (interaction_matrix.h).
//
// Units: m/s and rad/s. On a plan that is not metric the linear part is in
// units of the plan's translation per second until it is scaled by the
// metres-per-unit factor of Shen–Chesi (44).

#include <Eigen/Core>
#include <numbers>

namespace vsplan {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct CameraTwist {
  Eigen::Vector3d linear_camera_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_camera_radps = Eigen::Vector3d::Zero();

  Vector6d Stacked() const {
    Vector6d stacked;
    stacked << linear_camera_mps, angular_camera_radps;
    return stacked;
  }
  static CameraTwist FromStacked(const Vector6d& stacked) { return {stacked.head<3>(), stacked.tail<3>()}; }
  bool IsZero() const { return linear_camera_mps.isZero(0.0) && angular_camera_radps.isZero(0.0); }
};

// Speed limits of a robot. The defaults are ViSP's vpSimulatorCamera
// (1 m/s, 90 deg/s).
struct TwistLimits {
  double max_linear_mps = 1.0;
  double max_angular_radps = 0.5 * std::numbers::pi;
};

// The twist scaled by the single factor min(1, max_linear / |v|, max_angular
// / |omega|), so that its direction (and the path it drives) is kept. ViSP's
// vpRobot::saturateVelocities also scales all six components by one factor,
// but from per-axis limits; limits on the norms do not depend on the axes.
// The two agree whenever only one axis of each part moves (the retreats of
// Chaumette's conundrum). Precondition: both limits > 0.
CameraTwist SaturateTwist(const CameraTwist& twist, const TwistLimits& limits);

// The factor SaturateTwist applies (1 when the twist is within the limits).
double SaturationFactor(const CameraTwist& twist, const TwistLimits& limits);

}  // namespace vsplan
