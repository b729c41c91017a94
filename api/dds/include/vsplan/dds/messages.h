#pragma once
// The contract's samples as plain C++ (api/dds/idl/vsplan_tracking.idl has
// the field documentation), converted to and from the generated C types by
// the endpoints (endpoints.h). Stamps: wall-clock ns since the Unix epoch.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "vsplan/core/control/camera_twist.h"
#include "vsplan/core/tracking/tracked_plan.h"
#include "vsplan/core/tracking/tracking_controller.h"

namespace vsplan::dds {

// Topic names. ROS 2 topics are "rt/" + the ROS name (Ros2TopicName).
inline constexpr const char* kTrackingPlanTopic = "vsplan/tracking_plan";
inline constexpr const char* kTrackingReferenceTopic = "vsplan/tracking_reference";
inline constexpr const char* kRobotFeedbackTopic = "vsplan/robot_feedback";
inline constexpr const char* kExecutionControlTopic = "vsplan/execution_control";

struct TrackingPlanMessage {
  std::string execution_id;  // key
  std::string robot_id;
  std::string plan_id;
  std::int64_t stamp_ns = 0;
  TrackedPlan plan;
};

struct TrackingReferenceMessage {
  std::string robot_id;  // key
  std::string execution_id;
  std::string plan_id;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  ReferenceClock clock;  // t_s, w, lambda1, lambda2, final
};

struct MeasuredFeature {
  int point = 0;  // correspondence index
  bool visible = false;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

struct RobotFeedbackMessage {
  std::string robot_id;  // key
  std::string execution_id;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t reference_seq = 0;
  RobotState state = RobotState::kIdle;
  double t_s = 0.0;
  double w = 0.0;
  std::vector<MeasuredFeature> features;
  double feature_error_norm = 0.0;
  double feature_error_rms_px = 0.0;
  int visible_features = 0;
  CameraTwist twist;
};

enum class ExecutionCommand { kStart, kAbort };

struct ExecutionControlMessage {
  std::string robot_id;  // key
  std::string execution_id;
  ExecutionCommand command = ExecutionCommand::kStart;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
};

// geometry_msgs/msg/TwistStamped (api/dds/idl/ros2_twist_stamped.idl).
struct Ros2TwistStamped {
  std::int32_t stamp_sec = 0;
  std::uint32_t stamp_nanosec = 0;
  std::string frame_id;
  CameraTwist twist;
};

// "rt/" + the ROS name without its leading slash, e.g. "/r1/cmd_camvel" ->
// "rt/r1/cmd_camvel".
std::string Ros2TopicName(const std::string& ros_name);
// A ROS 2 name token made of robot_id: every character outside [A-Za-z0-9_]
// replaced by '_', and a leading digit prefixed with '_' (ROS 2 names do not
// allow '-' or a digit first).
std::string Ros2NameToken(const std::string& robot_id);

// Wall-clock now, ns since the Unix epoch (dds_time()).
std::int64_t NowNs();

}  // namespace vsplan::dds
