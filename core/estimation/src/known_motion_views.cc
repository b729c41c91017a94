#include "vsplan/core/estimation/known_motion_views.h"

#include <string>

#include "estimation_steps.h"

namespace vsplan {

Eigen::Vector3d LatestTargetOffsetM(const KnownMotionEstimate& estimate) {
  return estimate.target_translates && !estimate.views.empty() ? estimate.views.back().target_offset_m
                                                               : Eigen::Vector3d::Zero();
}

EstimateInView ExpressInView(const KnownMotionEstimate& estimate, const Eigen::Matrix3d& R_start_view,
                             const Eigen::Vector3d& t_start_view) {
  const Eigen::Matrix3d& R_start_desired = estimate.R_start_desired;
  const Eigen::Vector3d& t_start_desired = estimate.t_start_desired;
  EstimateInView in_view;
  in_view.R_view_desired = R_start_view.transpose() * R_start_desired;
  in_view.t_view_desired = R_start_view.transpose() * (t_start_desired - t_start_view);
  for (const Eigen::Vector3d& p_start : estimate.points_start) {
    in_view.points_view.push_back(R_start_view.transpose() * (p_start - t_start_view));
    in_view.target_model_desired.push_back(R_start_desired.transpose() * (p_start - t_start_desired));
  }
  return in_view;
}

Result<TargetModelProblem> TargetModelProblemInView(const KnownMotionEstimate& estimate, const CameraIntrinsics& camera,
                                                    const ViewPixels& pixels_view, const ViewPixels& pixels_desired,
                                                    const std::optional<MeasurementNoise>& measurement_noise) {
  const size_t n = estimate.points_start.size();
  VSPLAN_CHECK(pixels_view.size() == n && pixels_desired.size() == n && estimate.inliers.size() == n);
  if (!estimate.metric) {
    return MakeError(ErrorCode::kScaleRequired,
                     "the estimate is not metric (its known motion fixed no scale): it is no target model");
  }
  const EstimateInView in_view = ExpressInView(estimate, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  TargetModelProblem target;
  target.problem.camera = camera;
  target.problem.measurement_noise = measurement_noise;
  target.problem.target_model_desired_m.emplace();
  for (size_t j = 0; j < n; ++j) {
    if (!estimate.inliers[j] || !pixels_view[j] || !pixels_desired[j]) continue;
    target.problem.pixels_initial.push_back(*pixels_view[j]);
    target.problem.pixels_desired.push_back(*pixels_desired[j]);
    target.problem.target_model_desired_m->push_back(in_view.target_model_desired[j]);
    target.correspondences.push_back(static_cast<int>(j));
  }
  if (target.correspondences.size() < static_cast<size_t>(kMinCorrespondencesPnp)) {
    return MakeError(ErrorCode::kTooFewCorrespondences,
                     std::to_string(target.correspondences.size()) +
                         " inliers of the estimate are measured in both the view and the desired view; the target "
                         "model needs " +
                         std::to_string(kMinCorrespondencesPnp));
  }
  return target;
}

}  // namespace vsplan
