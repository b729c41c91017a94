#pragma once
// A known-motion estimate (known_motion_estimation.h) seen from another
// camera: the desired pose and the structure in the frame of one of its
// views (the current one of an execution, or any pose T_start_view), and the
// structure in the desired frame as a metric target model, so that planning
// from the current pose reuses the entry points of a request: the
// target-model path of EstimateRelativePose (pose_estimation.h) on the
// current and the desired pixels, then EstimateAndPlan or PlanCameraMotion
// (core/planners), the `initial` frame of that plan being the view's.
//
// Frames: T_view_desired = T_start_view^-1 T_start_desired, so
// R_view_desired = R_start_view^T R_start_desired and t_view_desired =
// R_start_view^T (t_start_desired - t_start_view); a point p_start is
// R_start_view^T (p_start - t_start_view) in the view and
// R_start_desired^T (p_start - t_start_desired) in the desired camera.
//
// Thread-safety: pure functions.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "vsplan/core/base/result.h"
#include "vsplan/core/estimation/known_motion_estimation.h"
#include "vsplan/core/estimation/measurement_noise.h"
#include "vsplan/core/estimation/pose_estimation.h"
#include "vsplan/core/geometry/camera.h"

namespace vsplan {

// In the estimate's units: metres when it is metric.
struct EstimateInView {
  Eigen::Matrix3d R_view_desired = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_view_desired = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points_view;           // one per correspondence
  std::vector<Eigen::Vector3d> target_model_desired;  // the same points in the desired frame
};

// Where a translating target had gone at the estimate's latest known view
// (KnownViewEstimate::target_offset_m, start frame, metres); zero for a
// still target. The camera relative to the target is then its kinematic
// pose translated by minus this.
Eigen::Vector3d LatestTargetOffsetM(const KnownMotionEstimate& estimate);

// The estimate in the frame of a camera at T_start_view (a refined view of
// the estimate, KnownMotionEstimate::views, or a predicted pose), in the
// estimate's units.
EstimateInView ExpressInView(const KnownMotionEstimate& estimate, const Eigen::Matrix3d& R_start_view,
                             const Eigen::Vector3d& t_start_view);

// The target-model problem of planning from a view: the view's pixels as the
// initial ones, the desired pixels, and the structure in the desired frame
// (metres), for the estimate's inliers that both views measure.
struct TargetModelProblem {
  EstimationProblem problem;
  std::vector<int> correspondences;  // the estimate's correspondence of each of the problem's
};

// Fails with scale_required when the estimate is not metric, and with
// too_few_correspondences when fewer than kMinCorrespondencesPnp inliers are
// measured in both views. Precondition (checked): both pixel lists have one
// entry per correspondence of the estimate.
Result<TargetModelProblem> TargetModelProblemInView(const KnownMotionEstimate& estimate, const CameraIntrinsics& camera,
                                                    const ViewPixels& pixels_view, const ViewPixels& pixels_desired,
                                                    const std::optional<MeasurementNoise>& measurement_noise);

}  // namespace vsplan
