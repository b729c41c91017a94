#pragma once
// The commanded camera twist as ROS 2's geometry_msgs/msg/TwistStamped over
// DDS (api/dds/idl/ros2_twist_stamped.idl), so that a ROS 2 driver or MoveIt
// Servo subscribes with no bridge: topic "rt/" + the ROS name, header.stamp
// the wall-clock time of the command, header.frame_id the camera's optical
// frame (REP 103: z forward, x right, y down, the camera frame of the twist).

#include <string>

#include "vsplan/core/control/camera_twist.h"
#include "vsplan/dds/endpoints.h"
#include "vsplan/dds/messages.h"

namespace vsplan::robot {

class Ros2TwistOutput {
 public:
  // ros_name: e.g. "/r1/cmd_camvel".
  static dds::DdsResult<Ros2TwistOutput> Create(const dds::Participant& participant, const std::string& ros_name,
                                                std::string frame_id);
  dds::DdsStatus Publish(const CameraTwist& twist_camera, std::int64_t stamp_ns);
  const std::string& topic() const { return topic_; }

 private:
  Ros2TwistOutput(dds::Writer<dds::Ros2TwistStamped> writer, std::string topic, std::string frame_id)
      : writer_(std::move(writer)), topic_(std::move(topic)), frame_id_(std::move(frame_id)) {}
  dds::Writer<dds::Ros2TwistStamped> writer_;
  std::string topic_;
  std::string frame_id_;
};

}  // namespace vsplan::robot
