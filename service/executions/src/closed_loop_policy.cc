#include "closed_loop_policy.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vsplan/api/revision_codec.h"
#include "vsplan/core/geometry/rotation.h"
#include "vsplan/core/tracking/planned_features.h"

namespace vsplan::service {

namespace {

using nlohmann::json;

Eigen::Matrix3d RowsOf(const json& rows) {
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = rows.at(i).at(j).get<double>();
  return R;
}

Eigen::Vector3d VectorOf(const json& v) {
  return {v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>()};
}

}  // namespace

Eigen::Isometry3d PoseOf(const json& rows, const json& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = RowsOf(rows);
  T.translation() = VectorOf(t);
  return T;
}

ViewPixels PixelsOf(const dds::RobotFeedbackMessage& feedback, std::size_t count) {
  ViewPixels pixels(count);
  for (const dds::MeasuredFeature& m : feedback.features)
    if (m.visible && m.point >= 0 && static_cast<std::size_t>(m.point) < count && m.pixel.allFinite())
      pixels[static_cast<std::size_t>(m.point)] = m.pixel;
  return pixels;
}

bool IsStill(const std::vector<dds::RobotFeedbackMessage>& window) {
  if (window.empty()) return false;
  Eigen::Vector3d linear = Eigen::Vector3d::Zero(), angular = Eigen::Vector3d::Zero();
  for (const dds::RobotFeedbackMessage& sample : window) {
    linear += sample.twist.linear_camera_mps;
    angular += sample.twist.angular_camera_radps;
  }
  const double n = static_cast<double>(window.size());
  return linear.norm() / n <= kStillLinearMps && angular.norm() / n <= kStillAngularRadps;
}

std::optional<LoopView> ViewOf(const dds::RobotFeedbackMessage& feedback, std::size_t count) {
  if (!feedback.T_start_camera) return std::nullopt;
  return LoopView{PixelsOf(feedback, count), *feedback.T_start_camera, {}};
}

std::optional<LoopView> AveragedView(const std::vector<dds::RobotFeedbackMessage>& window, std::size_t count) {
  if (window.empty()) return std::nullopt;
  std::vector<Eigen::Vector2d> sums(count, Eigen::Vector2d::Zero());
  std::vector<int> seen(count, 0);
  Eigen::Vector3d translation_sum = Eigen::Vector3d::Zero();
  for (const dds::RobotFeedbackMessage& sample : window) {
    if (!sample.T_start_camera) return std::nullopt;
    translation_sum += sample.T_start_camera->translation();
    const ViewPixels pixels = PixelsOf(sample, count);
    for (std::size_t j = 0; j < count; ++j) {
      if (!pixels[j]) continue;
      sums[j] += *pixels[j];
      ++seen[j];
    }
  }
  LoopView view;
  view.T_start_view = *window[window.size() / 2].T_start_camera;
  view.T_start_view.translation() = translation_sum / static_cast<double>(window.size());
  view.pixels.resize(count);
  for (std::size_t j = 0; j < count; ++j)
    if (seen[j] >= kProbeViewSeenShare * static_cast<double>(window.size())) view.pixels[j] = sums[j] / seen[j];
  return view;
}

TrackingStatus StatusOf(const TrackedPlan& plan, const dds::RobotFeedbackMessage& feedback) {
  const std::size_t count = plan.scene.correspondence_index.empty()
                                ? 0
                                : static_cast<std::size_t>(*std::max_element(plan.scene.correspondence_index.begin(),
                                                                             plan.scene.correspondence_index.end())) +
                                      1;
  const ViewPixels measured = PixelsOf(feedback, count);
  const PlannedFeatures planned = EvaluatePlannedFeatures(plan, std::clamp(feedback.w, 0.0, 1.0));
  TrackingStatus status;
  for (std::size_t k = 0; k < plan.scene.correspondence_index.size(); ++k) {
    const std::optional<Eigen::Vector2d>& seen = measured[static_cast<std::size_t>(plan.scene.correspondence_index[k])];
    if (!seen) {
      ++status.unseen;
    } else if (planned.features[k].pixel) {
      status.max_error_px = std::max(status.max_error_px, (*seen - *planned.features[k].pixel).norm());
    }
  }
  return status;
}

namespace {

// The measured pixel of each planned feature (nullopt: not seen).
std::vector<std::optional<Eigen::Vector2d>> MeasuredPlanned(const TrackedPlan& plan,
                                                            const dds::RobotFeedbackMessage& feedback) {
  std::vector<std::optional<Eigen::Vector2d>> measured(plan.scene.correspondence_index.size());
  for (const dds::MeasuredFeature& m : feedback.features) {
    for (std::size_t k = 0; k < plan.scene.correspondence_index.size(); ++k)
      if (m.visible && m.point == plan.scene.correspondence_index[k] && m.pixel.allFinite()) measured[k] = m.pixel;
  }
  return measured;
}

// Inside the image shrunk by the margin and out of the dead zone widened by it.
bool InsideMargin(const CameraIntrinsics& camera, const Eigen::Vector2d& pixel, double margin_px) {
  const bool inside = pixel.x() >= -0.5 + margin_px && pixel.x() <= camera.width - 0.5 - margin_px &&
                      pixel.y() >= -0.5 + margin_px && pixel.y() <= camera.height - 0.5 - margin_px;
  const bool clear_of_dead_zone =
      camera.dead_zone_radius_px <= 0.0 ||
      (pixel - Eigen::Vector2d(camera.cx, camera.cy)).norm() >= camera.dead_zone_radius_px + margin_px;
  return inside && clear_of_dead_zone;
}

}  // namespace

bool KeepsImageMargin(const TrackedPlan& plan, const dds::RobotFeedbackMessage& feedback, double margin_px) {
  const std::vector<std::optional<Eigen::Vector2d>> measured = MeasuredPlanned(plan, feedback);
  return std::all_of(measured.begin(), measured.end(), [&](const std::optional<Eigen::Vector2d>& pixel) {
    return pixel && InsideMargin(plan.scene.camera.intrinsics(), *pixel, margin_px);
  });
}

bool SeenFeaturesKeepImageMargin(const TrackedPlan& plan, const dds::RobotFeedbackMessage& feedback, double margin_px,
                                 int min_seen) {
  int seen = 0;
  for (const std::optional<Eigen::Vector2d>& pixel : MeasuredPlanned(plan, feedback)) {
    if (!pixel) continue;
    if (!InsideMargin(plan.scene.camera.intrinsics(), *pixel, margin_px)) return false;
    ++seen;
  }
  return seen >= min_seen;
}

double ImageMarginOf(const std::string& request_json) {
  try {
    return json::parse(request_json).value("constraints", json::object()).value("image_margin_px", 0.0);
  } catch (const json::exception&) {
    return 0.0;
  }
}

double TrackingErrorBoundPx(const json& summary) {
  const json margins = summary.value("margins", json::object());
  if (!margins.is_object() || !margins.contains("image_px")) return std::numeric_limits<double>::infinity();
  const json& image = margins["image_px"];
  if (!image.value("lower_bound", json(nullptr)).is_number() || !image.value("required", json(nullptr)).is_number())
    return std::numeric_limits<double>::infinity();
  const double room_px = image["lower_bound"].get<double>() - image["required"].get<double>();
  return std::max(kMinTrackingErrorBoundPx, kErrorShareOfImageRoom * room_px);
}

std::string RevisionJob(const std::string& request_json, const std::vector<json>& views,
                        const std::optional<RevisionStart>& start, const json& belief, int probes_left) {
  json job = {{"request", json::parse(request_json)}, {"views", views}};
  if (probes_left > 0) job["probes_left"] = probes_left;
  if (start) job["start"] = api::EncodeRevisionStart(*start);
  if (!belief.is_null()) job["belief"] = belief;
  return job.dump();
}

namespace {

// A belief's 1-sigma (nullopt: not given, or null — an information matrix
// that was singular).
std::optional<double> SigmaOf(const json& belief, const char* key) {
  const json sigma = belief.value(key, json(nullptr));
  if (!sigma.is_number()) return std::nullopt;
  return sigma.get<double>();
}

}  // namespace

std::optional<std::string> EstimateMoved(const json& previous, const json& refined) {
  if (previous.is_null() || refined.is_null()) return std::nullopt;
  try {
    const double rotation_deg =
        LogSO3(RowsOf(previous.at("R_start_desired")).transpose() * RowsOf(refined.at("R_start_desired"))).norm() *
        180.0 / M_PI;
    const double translation_m =
        (VectorOf(previous.at("t_start_desired_m")) - VectorOf(refined.at("t_start_desired_m"))).norm();
    const std::optional<double> refined_rotation = SigmaOf(refined, "rotation_sigma_deg");
    const std::optional<double> refined_translation = SigmaOf(refined, "translation_sigma_m");
    if (!refined_rotation || !refined_translation) return std::nullopt;  // nothing stated to trust it by
    // A previous estimate without a sigma is judged by the refined one's.
    const double rotation_sigma_deg = SigmaOf(previous, "rotation_sigma_deg").value_or(*refined_rotation);
    const double translation_sigma_m = SigmaOf(previous, "translation_sigma_m").value_or(*refined_translation);
    const bool improved = *refined_rotation <= kEstimateImprovedRatio * rotation_sigma_deg ||
                          *refined_translation <= kEstimateImprovedRatio * translation_sigma_m;
    if (rotation_deg <= kEstimateMovedSigmas * rotation_sigma_deg &&
        translation_m <= kEstimateMovedSigmas * translation_sigma_m && !improved)
      return std::nullopt;
    if (improved)
      return "the estimate sharpened to 1-sigma " + std::to_string(*refined_rotation) + " deg, " +
             std::to_string(*refined_translation) + " m (from " + std::to_string(rotation_sigma_deg) + " deg, " +
             std::to_string(translation_sigma_m) + " m), moving " + std::to_string(rotation_deg) + " deg and " +
             std::to_string(translation_m) + " m";
    return "the desired pose moved " + std::to_string(rotation_deg) + " deg and " + std::to_string(translation_m) +
           " m (1-sigma " + std::to_string(rotation_sigma_deg) + " deg, " + std::to_string(translation_sigma_m) + " m)";
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

}  // namespace vsplan::service
