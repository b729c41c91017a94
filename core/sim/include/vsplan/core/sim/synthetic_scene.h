#pragma once
// Synthetic two-view scenes with ground truth: the public scenario files are
// instances of SyntheticScene, and tests and benchmarks generate more.
// Frames as in pose_estimation.h.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "vsplan/core/estimation/pose_estimation.h"
#include "vsplan/core/geometry/camera.h"

namespace vsplan {

enum class NoiseDistribution { kNone, kUniform, kGaussian };

struct PixelNoise {
  NoiseDistribution distribution = NoiseDistribution::kNone;
  double magnitude_px = 0.0;  // half-width (uniform) or sigma (gaussian)
  std::uint64_t seed = 0;
};

struct SyntheticScene {
  CameraIntrinsics camera_true;
  CameraIntrinsics camera_estimate;  // what the user believes (calibration error)
  std::vector<Eigen::Vector3d> points_initial_m;
  Eigen::Matrix3d R_initial_desired = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_initial_desired_m = Eigen::Vector3d::Zero();
  PixelNoise noise;
  std::optional<double> camera_distance_m;  // scale a user may know
  bool with_target_model = false;           // user knows the target (desired frame)
};

// The estimation problem a user would send: pixels from camera_true with the
// seeded noise (u then v, initial then desired, point by point), intrinsics
// from camera_estimate, the target model (points in the desired frame) and the
// scale when the scene says the user has them. Fails with kPixelOutOfImage or
// kPixelNotBackProjectable naming the point when the truth cannot be seen,
// and with kInvalidCamera when camera_true is invalid. Precondition:
// noise.magnitude_px finite and >= 0.
Result<EstimationProblem> RenderEstimationProblem(const SyntheticScene& scene);

struct RandomSceneOptions {
  int min_points = 4;
  int max_points = 50;
  double planar_probability = 0.3;
  double max_xi = 1.3;
  double max_noise_px = 2.0;
  double max_focal_error = 0.05;  // relative error of fx, fy in camera_estimate
  double pure_rotation_probability = 0.0;
  double min_baseline_ratio = 0.1;  // camera-centre distance over the target distance
  double max_baseline_ratio = 0.6;
};

// A random, visible, non-degenerate scene (all points in both images, depth
// 0.3-2 m, baseline min-max_baseline_ratio of the target distance, and a translation whose
// parallax a pure rotation cannot explain to 3 px RMS). Deterministic in `seed`.
// Preconditions: 4 <= min_points <= max_points, probabilities in [0, 1],
// max_focal_error in [0, 1). Non-planar translating scenes get >= 8 points
// (the essential matrix needs them); pure rotations have no camera_distance_m.
// camera_estimate's principal point moves by up to max_focal_error * 0.2 * f.
SyntheticScene GenerateRandomScene(std::uint64_t seed, const RandomSceneOptions& options = {});

// Angle of R_a^T R_b, degrees; angle between two directions, degrees.
double RotationErrorDeg(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);
double DirectionErrorDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace vsplan
