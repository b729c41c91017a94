#include "vsplan/api/revision_codec.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "vsplan/api/plan_conversion.h"
#include "vsplan/api/request_codec.h"

namespace vsplan::api {

namespace {

using nlohmann::json;

json Rows(const Eigen::Matrix3d& R) {
  json rows = json::array();
  for (int i = 0; i < 3; ++i) rows.push_back({R(i, 0), R(i, 1), R(i, 2)});
  return rows;
}

json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

json OrNull(const std::optional<double>& value) { return value ? json(*value) : json(nullptr); }

json Points(const std::vector<Eigen::Vector3d>& points) {
  json list = json::array();
  for (const Eigen::Vector3d& p : points) list.push_back(Vector(p));
  return list;
}

json EncodeHypothesis(const PoseHypothesis& h) {
  json encoded = {{"R_initial_desired", Rows(h.R_initial_desired)},
                  {"t_initial_desired", Vector(h.t_initial_desired)},
                  {"points_initial", Points(h.points_initial)},
                  {"cost", h.cost},
                  {"prior_cost", h.prior_cost},
                  {"rms_px", h.rms_px}};
  if (h.plane_initial)
    encoded["plane"] = {{"normal", Vector(h.plane_initial->normal)}, {"distance", h.plane_initial->distance}};
  return encoded;
}

// Reads the members of the job, keeping the first violation.
class JobReader {
 public:
  std::vector<ApiError>& errors() { return errors_; }
  bool failed() const { return !errors_.empty(); }

  void Fail(const std::string& pointer, const std::string& message) {
    if (errors_.empty()) errors_.push_back({std::string(error_codes::kInvalidValue), pointer, pointer + " " + message});
  }

  const json* Member(const json& object, const char* name, const std::string& pointer, bool required = true) {
    if (!object.is_object()) {
      Fail(pointer, "must be an object");
      return nullptr;
    }
    const auto it = object.find(name);
    if (it == object.end() || it->is_null()) {
      if (required) Fail(pointer + "/" + name, "is required");
      return nullptr;
    }
    return &*it;
  }

  double Number(const json* value, const std::string& pointer) {
    if (value == nullptr) return 0.0;
    if (!value->is_number() || !std::isfinite(value->get<double>())) {
      Fail(pointer, "must be a finite number");
      return 0.0;
    }
    return value->get<double>();
  }

  Eigen::Vector3d Vector3(const json* value, const std::string& pointer) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    if (value == nullptr) return v;
    if (!value->is_array() || value->size() != 3) {
      Fail(pointer, "must be 3 numbers");
      return v;
    }
    for (int i = 0; i < 3; ++i) v[i] = Number(&(*value)[i], pointer + "/" + std::to_string(i));
    return v;
  }

  Eigen::Matrix3d Rotation(const json* value, const std::string& pointer) {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (value == nullptr) return R;
    if (!value->is_array() || value->size() != 3) {
      Fail(pointer, "must be 3 rows");
      return R;
    }
    for (int i = 0; i < 3; ++i) R.row(i) = Vector3(&(*value)[i], pointer + "/" + std::to_string(i)).transpose();
    if (!failed() && ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0.0))
      Fail(pointer, "must be a rotation");
    return R;
  }

  Eigen::Isometry3d Pose(const json& object, const char* rotation, const char* translation, const std::string& at) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Rotation(Member(object, rotation, at), at + "/" + rotation);
    T.translation() = Vector3(Member(object, translation, at), at + "/" + translation);
    return T;
  }

  ViewPixels Pixels(const json* value, std::size_t count, const std::string& pointer) {
    ViewPixels pixels(count);
    if (value == nullptr) return pixels;
    if (!value->is_array() || value->size() != count) {
      Fail(pointer, "must hold one pixel or null per correspondence (" + std::to_string(count) + ")");
      return pixels;
    }
    for (std::size_t i = 0; i < count; ++i) {
      const json& pixel = (*value)[i];
      if (pixel.is_null()) continue;
      const std::string at = pointer + "/" + std::to_string(i);
      if (!pixel.is_array() || pixel.size() != 2) {
        Fail(at, "must be [u, v] or null");
        continue;
      }
      pixels[i] = Eigen::Vector2d(Number(&pixel[0], at + "/0"), Number(&pixel[1], at + "/1"));
    }
    return pixels;
  }

  std::vector<Eigen::Vector3d> Points(const json* value, const std::string& pointer) {
    std::vector<Eigen::Vector3d> points;
    if (value == nullptr) return points;
    if (!value->is_array()) {
      Fail(pointer, "must be an array of points");
      return points;
    }
    for (std::size_t i = 0; i < value->size(); ++i)
      points.push_back(Vector3(&(*value)[i], pointer + "/" + std::to_string(i)));
    return points;
  }

 private:
  std::vector<ApiError> errors_;
};

LoopView DecodeView(JobReader& read, const json& view, std::size_t count, const std::string& at) {
  LoopView decoded;
  decoded.pixels = read.Pixels(read.Member(view, "pixels", at), count, at + "/pixels");
  decoded.T_start_view = read.Pose(view, "R_start_view", "t_start_view_m", at);
  return decoded;
}

RevisionStart DecodeStart(JobReader& read, const json& start, std::size_t count) {
  RevisionStart decoded;
  decoded.T_start_camera = read.Pose(start, "R_start_camera", "t_start_camera_m", "/start");
  decoded.pixels = read.Pixels(read.Member(start, "pixels", "/start"), count, "/start/pixels");
  if (const json* velocity = read.Member(start, "velocity", "/start", false)) {
    InitialRate rate;
    rate.linear_velocity_camera_mps = read.Vector3(read.Member(*velocity, "linear_camera_mps", "/start/velocity"),
                                                   "/start/velocity/linear_camera_mps");
    rate.angular_velocity_camera_radps = read.Vector3(read.Member(*velocity, "angular_camera_radps", "/start/velocity"),
                                                      "/start/velocity/angular_camera_radps");
    rate.lambda1_per_s =
        read.Number(read.Member(*velocity, "lambda1_per_s", "/start/velocity"), "/start/velocity/lambda1_per_s");
    decoded.velocity = rate;
  }
  return decoded;
}

PoseHypothesis DecodeHypothesis(JobReader& read, const json& h, const std::string& at) {
  PoseHypothesis decoded;
  decoded.R_initial_desired = read.Rotation(read.Member(h, "R_initial_desired", at), at + "/R_initial_desired");
  decoded.t_initial_desired = read.Vector3(read.Member(h, "t_initial_desired", at), at + "/t_initial_desired");
  decoded.points_initial = read.Points(read.Member(h, "points_initial", at), at + "/points_initial");
  decoded.cost = read.Number(read.Member(h, "cost", at), at + "/cost");
  decoded.prior_cost = read.Number(read.Member(h, "prior_cost", at), at + "/prior_cost");
  decoded.rms_px = read.Number(read.Member(h, "rms_px", at), at + "/rms_px");
  if (const json* plane = read.Member(h, "plane", at, false)) {
    decoded.plane_initial =
        ScenePlane{read.Vector3(read.Member(*plane, "normal", at + "/plane"), at + "/plane/normal"),
                   read.Number(read.Member(*plane, "distance", at + "/plane"), at + "/plane/distance")};
  }
  return decoded;
}

std::optional<double> OptionalNumber(JobReader& read, const json& object, const char* name, const std::string& at) {
  const json* value = read.Member(object, name, at, false);
  if (value == nullptr) return std::nullopt;
  return read.Number(value, at + "/" + name);
}

KnownMotionEstimate DecodeBelief(JobReader& read, const json& belief) {
  const std::string at = "/belief";
  KnownMotionEstimate decoded;
  decoded.R_start_desired = read.Rotation(read.Member(belief, "R_start_desired", at), at + "/R_start_desired");
  decoded.t_start_desired = read.Vector3(read.Member(belief, "t_start_desired_m", at), at + "/t_start_desired_m");
  const json* metric = read.Member(belief, "metric", at);
  decoded.metric = metric != nullptr && metric->is_boolean() && metric->get<bool>();
  decoded.points_start = read.Points(read.Member(belief, "points_start_m", at), at + "/points_start_m");
  if (const json* inliers = read.Member(belief, "inliers", at); inliers != nullptr && inliers->is_array())
    for (const json& inlier : *inliers) decoded.inliers.push_back(inlier.is_boolean() && inlier.get<bool>());
  if (decoded.inliers.size() != decoded.points_start.size()) read.Fail(at + "/inliers", "must match points_start_m");
  for (std::size_t i = 0; i < decoded.inliers.size(); ++i) {
    if (decoded.inliers[i]) {
      ++decoded.num_inliers;
    } else {
      decoded.rejected.push_back(static_cast<int>(i));
    }
  }
  decoded.metres_per_unit = OptionalNumber(read, belief, "metres_per_unit", at);
  decoded.rms_px = read.Number(read.Member(belief, "rms_px", at), at + "/rms_px");
  if (const json* h = read.Member(belief, "hypothesis", at)) {
    KnownMotionHypothesis hypothesis;
    hypothesis.refined = DecodeHypothesis(read, *h, at + "/hypothesis");
    hypothesis.inliers = decoded.inliers;
    hypothesis.num_inliers = decoded.num_inliers;
    hypothesis.metres_per_unit = decoded.metres_per_unit;
    decoded.hypotheses = {hypothesis};
  }
  const std::optional<double> rotation = OptionalNumber(read, belief, "rotation_sigma_deg", at);
  const std::optional<double> translation = OptionalNumber(read, belief, "translation_sigma_m", at);
  if (rotation && translation) {
    KnownMotionUncertainty uncertainty;
    uncertainty.rotation_deg = uncertainty.rotation_with_calibration_deg = *rotation;
    uncertainty.translation_m = uncertainty.translation_with_calibration_m = *translation;
    decoded.uncertainty = uncertainty;
  }
  if (const json* translates = read.Member(belief, "target_translates", at, false))
    decoded.target_translates = translates->is_boolean() && translates->get<bool>();
  decoded.separated = true;
  return decoded;
}

}  // namespace

json EncodeViewPixels(const ViewPixels& pixels) {
  json list = json::array();
  for (const std::optional<Eigen::Vector2d>& pixel : pixels)
    list.push_back(pixel ? json::array({pixel->x(), pixel->y()}) : json(nullptr));
  return list;
}

json EncodeLoopView(const LoopView& view) {
  return {{"pixels", EncodeViewPixels(view.pixels)},
          {"R_start_view", Rows(view.T_start_view.linear())},
          {"t_start_view_m", Vector(view.T_start_view.translation())}};
}

json EncodeRevisionStart(const RevisionStart& start) {
  json encoded = {{"R_start_camera", Rows(start.T_start_camera.linear())},
                  {"t_start_camera_m", Vector(start.T_start_camera.translation())},
                  {"pixels", EncodeViewPixels(start.pixels)}};
  if (start.velocity)
    encoded["velocity"] = {{"linear_camera_mps", Vector(start.velocity->linear_velocity_camera_mps)},
                           {"angular_camera_radps", Vector(start.velocity->angular_velocity_camera_radps)},
                           {"lambda1_per_s", start.velocity->lambda1_per_s}};
  return encoded;
}

json EncodeBelief(const KnownMotionEstimate& belief) {
  json inliers = json::array();
  for (const bool inlier : belief.inliers) inliers.push_back(inlier);
  const std::optional<KnownMotionUncertainty>& sigma = belief.uncertainty;
  return {
      {"R_start_desired", Rows(belief.R_start_desired)},
      {"t_start_desired_m", Vector(belief.t_start_desired)},
      {"metric", belief.metric},
      {"points_start_m", Points(belief.points_start)},
      {"inliers", inliers},
      {"metres_per_unit", OrNull(belief.metres_per_unit)},
      {"rotation_sigma_deg", sigma ? json(sigma->rotation_with_calibration_deg) : json(nullptr)},
      {"translation_sigma_m", sigma ? json(sigma->translation_with_calibration_m) : json(nullptr)},
      {"rms_px", belief.rms_px},
      {"target_translates", belief.target_translates},
      // Where the target had moved at the latest view (start frame).
      {"target_offset_m",
       belief.target_translates && !belief.views.empty() ? Vector(belief.views.back().target_offset_m) : json(nullptr)},
      {"target_offset_sigma_m", belief.target_translates && !belief.views.empty()
                                    ? OrNull(belief.views.back().target_offset_sigma_m)
                                    : json(nullptr)},
      {"hypothesis", EncodeHypothesis(belief.hypotheses.at(belief.chosen).refined)}};
}

ApiResult<NextRevisionInput> DecodeRevisionJob(const json& job) {
  JobReader read;
  const json* request_json = read.Member(job, "request", "");
  if (read.failed()) return std::move(read.errors());
  ApiResult<PlanRequest> request = DecodePlanRequest(*request_json);
  if (!request.ok()) {
    std::vector<ApiError> errors = request.error();
    for (ApiError& error : errors) error.pointer = "/request" + error.pointer;
    return errors;
  }
  NextRevisionInput input;
  input.problem = request->problem;
  input.constraints = ToPlanConstraints(request->constraints);
  input.planner = ToPlannerOptions(request->planner);
  input.probe.pixel_sigma_px = input.problem.measurement_noise.value_or(kDefaultMeasurementNoise).pixel_sigma_px;
  const std::size_t count = input.problem.pixels_initial.size();
  if (const json* views = read.Member(job, "views", "", false)) {
    if (!views->is_array()) read.Fail("/views", "must be an array");
    for (std::size_t i = 0; views->is_array() && i < views->size(); ++i)
      input.views.push_back(DecodeView(read, (*views)[i], count, "/views/" + std::to_string(i)));
  }
  if (const json* start = read.Member(job, "start", "", false)) input.start = DecodeStart(read, *start, count);
  if (const json* belief = read.Member(job, "belief", "", false)) {
    input.belief = DecodeBelief(read, *belief);
    if (input.belief->points_start.size() != count) read.Fail("/belief/points_start_m", "must hold one point each");
  }
  if (input.belief && input.views.empty()) read.Fail("/views", "must hold a view to refine the belief on");
  if (const json* probes_left = read.Member(job, "probes_left", "", false)) {
    if (!probes_left->is_number_integer() || probes_left->get<long long>() < 0 || probes_left->get<long long>() > 10) {
      read.Fail("/probes_left", "must be an integer from 0 to 10");
    } else {
      input.probes_left = probes_left->get<int>();
    }
  }
  if (read.failed()) return std::move(read.errors());
  return input;
}

json EncodeRevisionSummary(const NextRevision& revision) {
  json summary = {{"kind", RevisionKindName(revision.kind)},
                  {"R_start_initial", Rows(revision.T_start_initial.linear())},
                  {"t_start_initial_m", Vector(revision.T_start_initial.translation())}};
  if (revision.belief) summary["belief"] = EncodeBelief(*revision.belief);
  if (revision.probe) {
    const ProbePlan& probe = *revision.probe;
    summary["probe"] = {{"hypotheses", probe.certificates.size()},
                        {"separation_px", probe.separation.min_rms_px},
                        {"separation_sigmas", probe.separation.min_sigmas},
                        {"translation", probe.translation},
                        {"rotation_deg", probe.rotation_deg},
                        {"R_start_probe", Rows(probe.R_start_probe)},
                        {"t_start_probe", Vector(probe.t_start_probe)}};
  }
  return summary;
}

}  // namespace vsplan::api
