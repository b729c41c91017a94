#pragma once
// A prior on the relative pose: what an eye-in-hand robot knows from its own
// kinematics of where it was when it recorded the desired view. Frames as in
// pose_estimation.h: p_initial = R_initial_desired p_desired + t_initial_desired.
//
// The model is Gaussian: the rotation vector Log(R_prior^T R) has independent
// components of standard deviation rotation_sigma_deg, and each component of
// t has standard deviation translation_sigma_m. Estimation uses it twice
// (pose_estimation.h): to choose among hypotheses the pixels cannot separate
// (the two-fold ambiguity of a plane), and as a weak prior in the joint
// refinement. Without a known scale only the direction of t is compared
// (with the angular sigma translation_sigma_m / |t_prior|, and not at all
// when that exceeds kMaxPriorDirectionSigmaRad); a prior never sets the scale.

#include <Eigen/Core>
#include <optional>

#include "vsplan/core/base/result.h"

namespace vsplan {

struct PosePrior {
  Eigen::Matrix3d R_initial_desired = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_initial_desired_m = Eigen::Vector3d::Zero();  // metres
  double rotation_sigma_deg = 5.0;                                // > 0
  double translation_sigma_m = 0.05;                              // > 0
};

// A prior direction of t this uncertain (1 rad, 57 deg) tells nothing.
inline constexpr double kMaxPriorDirectionSigmaRad = 1.0;

// Empty when the prior is usable; otherwise invalid_pose_prior with the field
// relative to the prior object ("/R_initial_desired", "/rotation_sigma_deg",
// ...): R must be a rotation (orthonormal to 1e-6, determinant +1), every
// number finite, both sigmas > 0.
std::optional<Error> ValidatePosePrior(const PosePrior& prior);

}  // namespace vsplan
