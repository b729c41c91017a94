// The constraints and planner wire objects (request_codec.h, plan_request.h).

#include <array>
#include <string_view>

#include "vsplan/api/request_codec.h"
#include "wire_objects.h"

namespace vsplan::api::internal {
namespace {

constexpr std::array<std::string_view, 3> kPlannerMethodNames = {"maxmin", "sos", "pbvs"};
constexpr std::array<std::string_view, 2> kPlannerObjectiveNames = {"feasible", "max_margin"};
constexpr int kMaxPolynomialDegree = 4;
constexpr int kMaxHorizonSteps = 1000;

std::optional<ObstacleSpec> ReadObstacle(const Field& field) {
  const ViolationCheckpoint checkpoint(field);
  const ObjectReader object(field, {"center_m", "safe_distance_m"});
  if (!object.present()) return std::nullopt;
  ObstacleSpec obstacle;
  obstacle.center_m =
      ReadBoundedVector3(object.Required("center_m"), MetricCoordinate()).value_or(Eigen::Vector3d::Zero());
  obstacle.safe_distance_m =
      ReadNumber(object.Required("safe_distance_m"), MetricLength(/*positive=*/true)).value_or(0.0);
  return checkpoint.Checked(obstacle);
}

std::optional<WorkspaceHalfSpaceSpec> ReadHalfSpace(const Field& field) {
  const ViolationCheckpoint checkpoint(field);
  const ObjectReader object(field, {"normal", "offset_m"});
  if (!object.present()) return std::nullopt;
  WorkspaceHalfSpaceSpec half_space;
  const Field normal = object.Required("normal");
  if (const std::optional<Eigen::Vector3d> vector = ReadVector3(normal)) {
    if (vector->isZero(0.0)) normal.Report(error_codes::kInvalidValue, "must be a nonzero vector");
    half_space.normal = *vector;
  }
  half_space.offset_m = ReadNumber(object.Required("offset_m")).value_or(0.0);
  return checkpoint.Checked(half_space);
}

std::optional<int> ReadSmallInt(const Field& field, int min, int max) {
  const std::optional<std::int64_t> value = ReadInt(field, min, max);
  if (!value) return std::nullopt;
  return static_cast<int>(*value);
}

Json WriteObstacle(const ObstacleSpec& obstacle) {
  return {{"center_m", WriteVector(obstacle.center_m)}, {"safe_distance_m", obstacle.safe_distance_m}};
}

Json WriteHalfSpace(const WorkspaceHalfSpaceSpec& half_space) {
  return {{"normal", WriteVector(half_space.normal)}, {"offset_m", half_space.offset_m}};
}

// Writes `value` under `key` when present.
template <class T>
void WriteOptional(Json& object, const char* key, const std::optional<T>& value) {
  if (value) object[key] = *value;
}

template <class Spec, class Write>
void WriteOptionalArray(Json& object, const char* key, const std::optional<std::vector<Spec>>& specs, Write write) {
  if (!specs) return;
  Json array = Json::array();
  for (const Spec& spec : *specs) array.push_back(write(spec));
  object[key] = std::move(array);
}

template <class Enum, std::size_t N>
void WriteOptionalEnum(Json& object, const char* key, const std::optional<Enum>& value,
                       const std::array<std::string_view, N>& names) {
  if (value) object[key] = names[static_cast<std::size_t>(*value)];
}

}  // namespace

std::optional<PlanConstraintsSpec> ReadPlanConstraints(const Field& field) {
  const ViolationCheckpoint checkpoint(field);
  const ObjectReader object(field, {"image_margin_px", "min_depth_m", "obstacles", "workspace", "max_linear_speed_mps",
                                    "max_angular_speed_radps"});
  if (!object.present()) return std::nullopt;
  PlanConstraintsSpec constraints;
  constraints.image_margin_px = ReadNumber(object.Optional("image_margin_px"), NumberRange::NonNegative());
  constraints.min_depth_m = ReadNumber(object.Optional("min_depth_m"), MetricLength(/*positive=*/false));
  constraints.obstacles = ReadArrayOf(object.Optional("obstacles"), ReadObstacle, kMaxObstacles);
  constraints.workspace = ReadArrayOf(object.Optional("workspace"), ReadHalfSpace, kMaxWorkspaceHalfSpaces);
  constraints.max_linear_speed_mps = ReadNumber(object.Optional("max_linear_speed_mps"), NumberRange::Positive());
  constraints.max_angular_speed_radps = ReadNumber(object.Optional("max_angular_speed_radps"), NumberRange::Positive());
  return checkpoint.Checked(constraints);
}

Json WritePlanConstraints(const PlanConstraintsSpec& constraints) {
  Json object = Json::object();
  WriteOptional(object, "image_margin_px", constraints.image_margin_px);
  WriteOptional(object, "min_depth_m", constraints.min_depth_m);
  WriteOptionalArray(object, "obstacles", constraints.obstacles, WriteObstacle);
  WriteOptionalArray(object, "workspace", constraints.workspace, WriteHalfSpace);
  WriteOptional(object, "max_linear_speed_mps", constraints.max_linear_speed_mps);
  WriteOptional(object, "max_angular_speed_radps", constraints.max_angular_speed_radps);
  return object;
}

std::optional<PlannerSpec> ReadPlanner(const Field& field) {
  const ViolationCheckpoint checkpoint(field);
  const ObjectReader object(field, {"method", "rotation_degree", "translation_degree", "objective", "time_limit_ms",
                                    "sample_period_s", "horizon_steps"});
  if (!object.present()) return std::nullopt;
  PlannerSpec planner;
  planner.method = ReadEnum<PlannerMethod>(object.Optional("method"), kPlannerMethodNames);
  planner.rotation_degree = ReadSmallInt(object.Optional("rotation_degree"), 1, kMaxPolynomialDegree);
  planner.translation_degree = ReadSmallInt(object.Optional("translation_degree"), 1, kMaxPolynomialDegree);
  planner.objective = ReadEnum<PlannerObjective>(object.Optional("objective"), kPlannerObjectiveNames);
  planner.time_limit_ms = ReadNumber(object.Optional("time_limit_ms"), NumberRange::Positive());
  planner.sample_period_s =
      ReadNumber(object.Optional("sample_period_s"), NumberRange{kMinSamplePeriodS, kMaxSamplePeriodS, false});
  planner.horizon_steps = ReadSmallInt(object.Optional("horizon_steps"), 1, kMaxHorizonSteps);
  return checkpoint.Checked(planner);
}

Json WritePlanner(const PlannerSpec& planner) {
  Json object = Json::object();
  WriteOptionalEnum(object, "method", planner.method, kPlannerMethodNames);
  WriteOptional(object, "rotation_degree", planner.rotation_degree);
  WriteOptional(object, "translation_degree", planner.translation_degree);
  WriteOptionalEnum(object, "objective", planner.objective, kPlannerObjectiveNames);
  WriteOptional(object, "time_limit_ms", planner.time_limit_ms);
  WriteOptional(object, "sample_period_s", planner.sample_period_s);
  WriteOptional(object, "horizon_steps", planner.horizon_steps);
  return object;
}

}  // namespace vsplan::api::internal
