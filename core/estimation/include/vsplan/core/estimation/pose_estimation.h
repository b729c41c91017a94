#pragma once
// Relative pose and structure from two views of a target: the entry point of
// estimation. Frames: `initial` is the camera at the start (the reference of a
// plan), `desired` the camera of the recorded view; p_initial =
// R_initial_desired p_desired + t_initial_desired (Shen–Chesi (1), {R, t}).
//
// Pipeline (Shen–Chesi §3.1–3.2, Chesi 2009 §3.3):
//   1. validate; back-project every pixel to a unit bearing of the unified model;
//   2. without a target model, fit by seeded RANSAC three models and choose
//      one by Torr's GRIC: the essential matrix (8-point, Hartley-normalized on
//      the virtual plane), the homography (4-point DLT; planar targets), and
//      the pure rotation (infinite homography; no parallax);
//      with a target model: PnP (P3P inside RANSAC, then EPnP / IPPE);
//   3. triangulate and choose among the decompositions by cheirality;
//   4. jointly refine rotation, translation and every point by minimizing the
//      reprojection error in pixels in both views (Shen–Chesi (13)–(22)).
//   5. apply a known camera-centre distance to fix the scale.
//
// Thread-safety: a pure function; safe to call concurrently.

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include "vsplan/core/base/result.h"
#include "vsplan/core/geometry/camera.h"

namespace vsplan {

struct EstimationProblem {
  CameraIntrinsics camera;                      // the intrinsics the user believes
  std::vector<Eigen::Vector2d> pixels_initial;  // px, one per correspondence
  std::vector<Eigen::Vector2d> pixels_desired;  // px, same order
  // Optional metric target model: the points in the desired camera frame, in
  // correspondence order (metres).
  std::optional<std::vector<Eigen::Vector3d>> target_model_desired_m;
  // Optional distance between the initial and desired camera centres (metres).
  std::optional<double> camera_distance_m;
};

struct EstimationOptions {
  // Inlier threshold on the residual, a distance in the joint image space of
  // both views (pixels); 4 px keeps 2-sigma inliers at 2 px of noise.
  double ransac_threshold_px = 4.0;
  double ransac_confidence = 0.999;  // stop when an outlier-free sample was drawn with this probability
  int ransac_max_iterations = 1000;
  std::uint64_t ransac_seed = 0x5eed;   // same seed, same answer
  double expected_noise_px = 1.0;       // sigma of the pixel noise assumed by GRIC model selection
  bool refine = true;                   // joint reprojection-error refinement
  int refinement_max_iterations = 100;  // per Levenberg–Marquardt run
  // When given, RANSAC draws no more samples (after its first) and the
  // refinement takes no more steps past this time: the estimate is then the
  // best found so far, and an estimate that found no usable model fails as
  // it would with fewer draws. EstimateAndPlan sets it from time_limit_ms.
  std::optional<std::chrono::steady_clock::time_point> deadline;
};

enum class EstimationMethod { kEssential, kHomography, kPureRotation, kPnp };
const char* EstimationMethodName(EstimationMethod method);  // "essential", "homography", ...

struct RelativePoseEstimate {
  EstimationMethod method = EstimationMethod::kEssential;
  Eigen::Matrix3d R_initial_desired = Eigen::Matrix3d::Identity();
  // Unit norm when !metric (the essential/homography scale gauge), metres when
  // metric, exactly zero for a pure rotation.
  Eigen::Vector3d t_initial_desired = Eigen::Vector3d::Zero();
  bool metric = false;
  // False for a pure rotation: points_initial are then unit bearings.
  bool has_depth = true;
  // Target points in the initial camera frame (units of t), one per
  // correspondence; outliers are triangulated with the final pose too.
  std::vector<Eigen::Vector3d> points_initial;
  std::vector<bool> inliers;
  int num_inliers = 0;
  // Pixel reprojection RMS over the inliers, final and before refinement.
  double rms_initial_px = 0.0;
  double rms_desired_px = 0.0;
  double linear_rms_initial_px = 0.0;
  double linear_rms_desired_px = 0.0;
  int refinement_iterations = 0;
  // Homography only: the two-fold ambiguity of a plane seen in two views was
  // resolved by preferring the plane seen more frontally (Malis–Vargas 2007).
  bool ambiguous = false;
  std::optional<Eigen::Matrix3d> alternative_R_initial_desired;
  std::optional<Eigen::Vector3d> alternative_t_initial_desired;
};

// Minimum correspondences per method.
constexpr int kMinCorrespondencesEssential = 8;
constexpr int kMinCorrespondencesPlanar = 4;
constexpr int kMinCorrespondencesPnp = 4;

Result<RelativePoseEstimate> EstimateRelativePose(const EstimationProblem& problem,
                                                  const EstimationOptions& options = {});

// Validation alone (what EstimateRelativePose checks first); exposed so that
// the API can report input errors without running estimation.
std::optional<Error> ValidateEstimationProblem(const EstimationProblem& problem);

}  // namespace vsplan
