#include "vsplan/api/scenario_codec.h"

#include <Eigen/LU>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "json_fields.h"
#include "wire_objects.h"

namespace vsplan::api {
namespace internal {
namespace {

constexpr std::array<std::string_view, 3> kNoiseDistributionNames = {"none", "uniform", "gaussian"};
// Entrywise tolerance on R^T R - I: the files carry R to full double precision.
constexpr double kOrthonormalityTolerance = 1e-6;

std::optional<PixelNoise> ReadNoise(const Field& field) {
  const ViolationCheckpoint checkpoint(field);
  const ObjectReader object(field, {"distribution", "magnitude", "seed"});
  if (!object.present()) return std::nullopt;
  PixelNoise noise;
  noise.distribution = ReadEnum<NoiseDistribution>(object.Required("distribution"), kNoiseDistributionNames)
                           .value_or(NoiseDistribution::kNone);
  noise.magnitude_px = ReadNumber(object.Optional("magnitude"), NumberRange::NonNegative()).value_or(0.0);
  noise.seed = static_cast<std::uint64_t>(
      ReadInt(object.Optional("seed"), 0, std::numeric_limits<std::int64_t>::max()).value_or(0));
  return checkpoint.Checked(noise);
}

// A rotation matrix given as three rows: orthonormal and right-handed.
std::optional<Eigen::Matrix3d> ReadRotation(const Field& field) {
  const std::optional<Eigen::Matrix3d> R = ReadMatrix3Rows(field);
  if (!R) return std::nullopt;
  const double orthonormality_error = (R->transpose() * *R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orthonormality_error <= kOrthonormalityTolerance) || !(R->determinant() > 0.0)) {
    field.Report(error_codes::kInvalidValue,
                 "must be a rotation matrix (|R^T R - I| <= 1e-6 entrywise, det R = +1); "
                 "|R^T R - I| = " +
                     Json(orthonormality_error).dump() + ", det R = " + Json(R->determinant()).dump());
    return std::nullopt;
  }
  return R;
}

// T_initial_desired: the desired camera's pose in the initial camera frame.
// Violations are left for the caller's checkpoint.
void ReadDesiredPose(const Field& field, SyntheticScene* scene) {
  const ObjectReader object(field, {"R", "t_m"});
  scene->R_initial_desired = ReadRotation(object.Required("R")).value_or(Eigen::Matrix3d::Identity());
  scene->t_initial_desired_m = ReadVector3(object.Required("t_m")).value_or(Eigen::Vector3d::Zero());
}

std::optional<StraightLineBreaks> ReadStraightLineBreaks(const Field& field) {
  const ViolationCheckpoint checkpoint(field);
  const ObjectReader object(field, {"image", "depth", "obstacle"});
  if (!object.present()) return std::nullopt;
  StraightLineBreaks breaks;
  breaks.image = ReadBool(object.Required("image")).value_or(false);
  breaks.depth = ReadBool(object.Required("depth")).value_or(false);
  breaks.obstacle = ReadBool(object.Required("obstacle")).value_or(false);
  return checkpoint.Checked(breaks);
}

std::optional<SyntheticScene> ReadScene(const ObjectReader& object) {
  const ViolationCheckpoint checkpoint(object.field());
  SyntheticScene scene;
  scene.camera_true = ReadCamera(object.Required("camera_true")).value_or(CameraIntrinsics{});
  scene.camera_estimate = ReadCamera(object.Optional("camera_estimate")).value_or(scene.camera_true);
  scene.points_initial_m =
      ReadArrayOf(object.Required("points_initial_m"), ReadVector3).value_or(std::vector<Eigen::Vector3d>{});
  ReadDesiredPose(object.Required("T_initial_desired"), &scene);
  scene.noise = ReadNoise(object.Required("noise_px")).value_or(PixelNoise{});
  scene.camera_distance_m = ReadScale(object.Optional("scale"));
  scene.with_target_model = ReadBool(object.Optional("with_target_model")).value_or(false);
  return checkpoint.Checked(std::move(scene));
}

std::optional<Scenario> ReadScenario(const Field& document) {
  const ViolationCheckpoint checkpoint(document);
  const ObjectReader object(
      document, {"name", "description", "camera_true", "camera_estimate", "points_initial_m", "T_initial_desired",
                 "noise_px", "scale", "with_target_model", "constraints", "planner", "straight_line_breaks"});
  if (!object.present()) return std::nullopt;
  Scenario scenario;
  scenario.name = ReadString(object.Required("name")).value_or("");
  scenario.description = ReadString(object.Optional("description")).value_or("");
  scenario.scene = ReadScene(object).value_or(SyntheticScene{});
  scenario.constraints = ReadPlanConstraints(object.Optional("constraints"));
  scenario.planner = ReadPlanner(object.Optional("planner"));
  scenario.straight_line_breaks = ReadStraightLineBreaks(object.Optional("straight_line_breaks"));
  return checkpoint.Checked(std::move(scenario));
}

}  // namespace
}  // namespace internal

ApiResult<Scenario> ParseScenario(std::string_view text) {
  return internal::ParseAndDecode<Scenario>(text, DecodeScenario);
}

ApiResult<Scenario> DecodeScenario(const nlohmann::json& document) {
  return internal::ReadDocument<Scenario>(document, internal::ReadScenario);
}

Result<PlanRequest> RenderPlanRequest(const Scenario& scenario) {
  Result<EstimationProblem> problem = RenderEstimationProblem(scenario.scene);
  if (!problem.ok()) return problem.error();
  return PlanRequest{std::move(problem).value(), scenario.constraints, scenario.planner};
}

}  // namespace vsplan::api
