#include "vsplan/api/estimate_codec.h"

#include "json_fields.h"

namespace vsplan::api {
namespace {

using internal::Json;

// {"initial": ..., "desired": ...}: one number per view, pixels.
Json PerView(double initial_px, double desired_px) { return {{"initial", initial_px}, {"desired", desired_px}}; }

Json WritePoints(const std::vector<Eigen::Vector3d>& points) {
  Json array = Json::array();
  for (const Eigen::Vector3d& point : points) array.push_back(internal::WriteVector(point));
  return array;
}

}  // namespace

nlohmann::json EncodeEstimate(const RelativePoseEstimate& estimate) {
  Json inliers = Json::array();
  for (const bool inlier : estimate.inliers) inliers.push_back(inlier);
  Json body = {
      {"method", EstimationMethodName(estimate.method)},
      {"R_initial_desired", internal::WriteMatrixRows(estimate.R_initial_desired)},
      {"t_initial_desired", internal::WriteVector(estimate.t_initial_desired)},
      {"scale", estimate.metric ? "metric" : "unit"},
      {"has_depth", estimate.has_depth},
      {"points_initial", WritePoints(estimate.points_initial)},
      {"inliers", std::move(inliers)},
      {"num_inliers", estimate.num_inliers},
      {"reprojection_rms_px", PerView(estimate.rms_initial_px, estimate.rms_desired_px)},
      {"linear_reprojection_rms_px", PerView(estimate.linear_rms_initial_px, estimate.linear_rms_desired_px)},
      {"refinement_iterations", estimate.refinement_iterations},
      {"ambiguous", estimate.ambiguous},
  };
  if (estimate.alternative_R_initial_desired && estimate.alternative_t_initial_desired) {
    body["alternative"] = {{"R_initial_desired", internal::WriteMatrixRows(*estimate.alternative_R_initial_desired)},
                           {"t_initial_desired", internal::WriteVector(*estimate.alternative_t_initial_desired)}};
  }
  return body;
}

}  // namespace vsplan::api
