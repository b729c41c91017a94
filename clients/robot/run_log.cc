#include "run_log.h"

#include <nlohmann/json.hpp>

namespace vsplan::robot {

namespace {

using Json = nlohmann::json;

Json Vector(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json Rows(const Eigen::Matrix3d& R) {
  Json rows = Json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(Json::array({R(i, 0), R(i, 1), R(i, 2)}));
  return rows;
}

}  // namespace

std::optional<RunLog> RunLog::Open(const std::string& path) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) return std::nullopt;
  return RunLog(std::move(file));
}

void RunLog::Write(const LogLine& line) {
  const ControlStep& c = *line.control;
  Json pixels = Json::array(), visible = Json::array();
  for (const std::optional<Eigen::Vector2d>& pixel : line.frame->pixels) {
    pixels.push_back(pixel ? Json::array({pixel->x(), pixel->y()}) : Json(nullptr));
    visible.push_back(pixel.has_value());
  }
  Json body = {
      {"step", line.step},
      {"time_s", line.time_s},
      {"state", RobotStateName(c.state)},
      {"w", c.w},
      {"pixels", std::move(pixels)},
      {"visible", std::move(visible)},
      {"twist",
       {{"linear_mps", Vector(c.twist.linear_camera_mps)}, {"angular_radps", Vector(c.twist.angular_camera_radps)}}},
      {"error_rms_px", c.error_rms_px},
      {"usable_features", c.usable_features},
      {"depth_source", DepthSourceName(c.depth_source)},
      {"saturation", c.saturation},
      {"guarded", c.guarded}};
  if (line.pose) {
    body["R"] = Rows(line.pose->R_initial_camera);
    body["t"] = Vector(line.pose->t_initial_camera);
  }
  if (!line.execution_id.empty()) body["execution_id"] = line.execution_id;
  file_ << body.dump() << '\n';
  file_.flush();
}

}  // namespace vsplan::robot
