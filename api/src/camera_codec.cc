// The camera wire object (request_codec.h): a unified camera, or a pinhole
// (the unified model with xi = 0, written without "xi").

#include <array>
#include <limits>
#include <string_view>

#include "wire_objects.h"

namespace vsplan::api::internal {
namespace {

enum class CameraModel { kPinhole, kUnified };
constexpr std::array<std::string_view, 2> kCameraModelNames = {"pinhole", "unified"};

// xi: required and >= 0 for a unified camera, absent (0) for a pinhole.
double ReadXi(const ObjectReader& object, CameraModel model) {
  if (model == CameraModel::kUnified) {
    return ReadNumber(object.Required("xi"), NumberRange::NonNegative()).value_or(0.0);
  }
  if (object.Has("xi")) {
    object.Optional("xi").Report(error_codes::kInvalidValue,
                                 "is only allowed with model \"unified\" (a pinhole camera has xi = 0)");
  }
  return 0.0;
}

int ReadImageSide(const Field& field) {
  return static_cast<int>(ReadInt(field, 1, std::numeric_limits<int>::max()).value_or(0));
}

}  // namespace

std::optional<CameraIntrinsics> ReadCamera(const Field& field) {
  const ViolationCheckpoint checkpoint(field);
  const ObjectReader object(field,
                            {"model", "fx", "fy", "cx", "cy", "skew", "xi", "width", "height", "dead_zone_radius_px"});
  if (!object.present()) return std::nullopt;
  CameraIntrinsics camera;
  const std::optional<CameraModel> model = ReadEnum<CameraModel>(object.Required("model"), kCameraModelNames);
  camera.fx = ReadNumber(object.Required("fx"), NumberRange::Positive()).value_or(0.0);
  camera.fy = ReadNumber(object.Required("fy"), NumberRange::Positive()).value_or(0.0);
  camera.cx = ReadNumber(object.Required("cx")).value_or(0.0);
  camera.cy = ReadNumber(object.Required("cy")).value_or(0.0);
  camera.skew = ReadNumber(object.Optional("skew")).value_or(0.0);
  if (model) camera.xi = ReadXi(object, *model);
  camera.width = ReadImageSide(object.Required("width"));
  camera.height = ReadImageSide(object.Required("height"));
  camera.dead_zone_radius_px =
      ReadNumber(object.Optional("dead_zone_radius_px"), NumberRange::NonNegative()).value_or(0.0);
  return checkpoint.Checked(camera);
}

Json WriteCamera(const CameraIntrinsics& camera) {
  const CameraModel model = camera.xi == 0.0 ? CameraModel::kPinhole : CameraModel::kUnified;
  Json object = {{"model", kCameraModelNames[static_cast<std::size_t>(model)]},
                 {"fx", camera.fx},
                 {"fy", camera.fy},
                 {"cx", camera.cx},
                 {"cy", camera.cy}};
  if (camera.skew != 0.0) object["skew"] = camera.skew;
  if (model == CameraModel::kUnified) object["xi"] = camera.xi;
  object["width"] = camera.width;
  object["height"] = camera.height;
  if (camera.dead_zone_radius_px > 0.0) object["dead_zone_radius_px"] = camera.dead_zone_radius_px;
  return object;
}

}  // namespace vsplan::api::internal
