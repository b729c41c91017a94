#include "vsplan/api/plan_codec.h"

#include <cmath>

#include "json_fields.h"
#include "vsplan/api/estimate_codec.h"
#include "vsplan/core/certify/constraint_atoms.h"
#include "vsplan/core/path/sampled_motion.h"
#include "vsplan/core/planners/plan_samples.h"
#include "wire_objects.h"

namespace vsplan::api {
namespace {

using internal::Json;

constexpr ConstraintKind kKinds[] = {ConstraintKind::kImage, ConstraintKind::kDepth, ConstraintKind::kDeadZone,
                                     ConstraintKind::kObstacle, ConstraintKind::kWorkspace};

std::string_view SideName(ImageSide side) {
  switch (side) {
    case ImageSide::kLeft:
      return "left";
    case ImageSide::kRight:
      return "right";
    case ImageSide::kTop:
      return "top";
    case ImageSide::kBottom:
      return "bottom";
  }
  return "left";
}

bool IsFeatureKind(ConstraintKind kind) {
  return kind == ConstraintKind::kImage || kind == ConstraintKind::kDepth || kind == ConstraintKind::kDeadZone;
}

// A number, or null for -infinity (no lower bound could be proven).
Json NumberOrNull(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json WriteMinimum(const ConstraintMinimum& m, const PlanningScene& scene) {
  const int index = IsFeatureKind(m.atom.kind) ? scene.correspondence_index[m.atom.index] : m.atom.index;
  Json body = {{"kind", ConstraintKindName(m.atom.kind)},
               {"value", m.value},
               {"lower_bound", NumberOrNull(m.lower_bound)},
               {"required", m.atom.required},
               {"slack", NumberOrNull(m.slack())},
               {"w", m.w},
               {"index", index}};
  if (m.atom.kind == ConstraintKind::kImage) body["side"] = SideName(m.atom.side);
  return body;
}

template <class Vector>
Json WriteVectors(const std::vector<Vector>& vectors) {
  Json array = Json::array();
  for (const Vector& v : vectors) array.push_back(internal::WriteVector(v));
  return array;
}

Json WriteEulerParameters(const std::vector<Eigen::Vector4d>& coefficients) {
  Json array = Json::array();
  for (const Eigen::Vector4d& r : coefficients) array.push_back({r(0), r(1), r(2), r(3)});
  return array;
}

Json WriteTrajectory(const Plan& plan, const PlanSamples& samples) {
  Json trajectory;
  if (plan.path) {
    trajectory["parametrization"] = "polynomial";
    trajectory["coefficients"] = {{"rotation_degree", plan.path->rotation_degree()},
                                  {"translation_degree", plan.path->translation_degree()},
                                  {"rotation", WriteEulerParameters(plan.path->rotation_coefficients())},
                                  {"translation", WriteVectors(plan.path->translation_coefficients())}};
  } else if (plan.motion) {
    trajectory["parametrization"] = "sampled_motion";
    std::vector<Eigen::Vector3d> linear_velocity_camera;
    for (int k = 0; k < StepCount(*plan.motion); ++k)
      linear_velocity_camera.push_back(LinearVelocityCamera(*plan.motion, k));
    trajectory["motion"] = {
        {"sample_period_s", plan.motion->sample_period_s},
        {"linear_velocity_camera_mps", WriteVectors(linear_velocity_camera)},
        {"linear_velocity_initial_mps", WriteVectors(plan.motion->linear_velocity_initial_mps)},
        {"angular_velocity_camera_radps", WriteVectors(plan.motion->angular_velocity_camera_radps)}};
  }
  Json poses = Json::array();
  for (const PoseSample& pose : samples.poses) {
    poses.push_back({{"w", pose.w},
                     {"R", internal::WriteMatrixRows(pose.R_initial_camera)},
                     {"t", internal::WriteVector(pose.t_initial_camera)}});
  }
  trajectory["samples"] = std::move(poses);
  return trajectory;
}

Json WriteFeatureTrajectories(const std::vector<std::vector<std::optional<Eigen::Vector2d>>>& trajectories,
                              const PlanningScene& scene, const char* key) {
  Json array = Json::array();
  for (size_t i = 0; i < trajectories.size(); ++i) {
    Json points = Json::array();
    for (const std::optional<Eigen::Vector2d>& p : trajectories[i])
      points.push_back(p ? internal::WriteVector(*p) : Json(nullptr));
    array.push_back({{"point", scene.correspondence_index[i]}, {key, std::move(points)}});
  }
  return array;
}

Json WriteMargins(const PathCertificate& certificate, const PlanningScene& scene) {
  Json margins = Json::object();
  for (ConstraintKind kind : kKinds) {
    const std::optional<ConstraintMinimum> smallest = certificate.SmallestOfKind(kind);
    if (!smallest) continue;
    Json entry = WriteMinimum(*smallest, scene);
    entry.erase("kind");
    margins[std::string(ConstraintKindName(kind))] = std::move(entry);
  }
  return margins;
}

Json WriteConstraints(const PlanConstraints& constraints) {
  Json obstacles = Json::array();
  for (const Obstacle& o : constraints.obstacles)
    obstacles.push_back(
        {{"center_m", internal::WriteVector(o.center_initial_m)}, {"safe_distance_m", o.safe_distance_m}});
  Json workspace = Json::array();
  for (const WorkspaceHalfSpace& h : constraints.workspace) {
    const double norm = h.normal_initial.norm();
    workspace.push_back(
        {{"normal", internal::WriteVector(Eigen::Vector3d(h.normal_initial / norm))}, {"offset_m", h.offset_m / norm}});
  }
  Json body = {{"image_margin_px", constraints.image_margin_px},
               {"obstacles", std::move(obstacles)},
               {"workspace", std::move(workspace)}};
  if (constraints.min_depth_m) body["min_depth_m"] = *constraints.min_depth_m;
  if (constraints.max_linear_speed_mps) body["max_linear_speed_mps"] = *constraints.max_linear_speed_mps;
  if (constraints.max_angular_speed_radps) body["max_angular_speed_radps"] = *constraints.max_angular_speed_radps;
  return body;
}

Json WriteCertificate(const Plan& plan, const PlanningScene& scene) {
  const PathCertificate& c = plan.certificate;
  Json body = {{"certified", c.certified},
               {"method", plan.path ? "bernstein_interval_proof" : "lipschitz_subdivision"},
               {"atoms", c.minima.size()},
               {"binding", c.binding >= 0 ? WriteMinimum(c.minima[c.binding], scene) : Json(nullptr)}};
  if (plan.sos_min_gram_eigenvalue && plan.sos_max_residual)
    body["sos"] = {{"min_gram_eigenvalue", *plan.sos_min_gram_eigenvalue}, {"max_residual", *plan.sos_max_residual}};
  return body;
}

}  // namespace

nlohmann::json EncodeFeatureCounts(const PlanningRun& run) {
  return {{"given", run.estimate.inliers.size()},
          {"kept", run.scene.correspondence_index.size()},
          {"rejected", run.estimate.rejected}};
}

nlohmann::json EncodePlan(const PlanningRun& run, int sample_count) {
  const Plan& plan = run.plan;
  Json body = {{"status", PlanStatusName(plan.status)},
               {"certified", plan.status == PlanStatus::kCertified},
               {"features", EncodeFeatureCounts(run)},
               {"method", PlannerMethodName(plan.method)},
               {"metric", run.scene.metric},
               {"camera", internal::WriteCamera(run.scene.camera.intrinsics())},
               {"constraints", WriteConstraints(run.constraints)},
               {"estimate", EncodeEstimate(run.estimate)}};
  if (plan.path || plan.motion) {
    const PlanSamples samples = SamplePlan(plan, run.scene, sample_count);
    body["trajectory"] = WriteTrajectory(plan, samples);
    body["image_trajectories"] = WriteFeatureTrajectories(samples.pixels, run.scene, "pixels");
    body["virtual_trajectories"] = WriteFeatureTrajectories(samples.virtual_points, run.scene, "points");
    body["margins"] = WriteMargins(plan.certificate, run.scene);
  }
  body["certificate"] = WriteCertificate(plan, run.scene);
  body["solver"] = {{"name", plan.solver.name},
                    {"status", plan.solver.status},
                    {"iterations", plan.solver.iterations},
                    {"solves", plan.solver.solves}};
  body["timings_ms"] = {
      {"estimation", run.estimation_ms}, {"planning", plan.planning_ms}, {"certification", plan.certification_ms}};
  return body;
}

}  // namespace vsplan::api
