#include "ros2_output.h"

namespace vsplan::robot {

dds::DdsResult<Ros2TwistOutput> Ros2TwistOutput::Create(const dds::Participant& participant,
                                                        const std::string& ros_name, std::string frame_id) {
  const std::string topic = dds::Ros2TopicName(ros_name);
  dds::DdsResult<dds::Writer<dds::Ros2TwistStamped>> writer =
      dds::Writer<dds::Ros2TwistStamped>::Create(participant, topic, dds::Ros2TwistQos());
  if (!writer.ok()) return writer.error();
  return Ros2TwistOutput(std::move(writer).value(), topic, std::move(frame_id));
}

dds::DdsStatus Ros2TwistOutput::Publish(const CameraTwist& twist_camera, std::int64_t stamp_ns) {
  dds::Ros2TwistStamped message;
  // builtin_interfaces/Time: seconds and the non-negative nanoseconds within.
  message.stamp_sec = static_cast<std::int32_t>(stamp_ns / 1000000000);
  message.stamp_nanosec = static_cast<std::uint32_t>(stamp_ns % 1000000000);
  message.frame_id = frame_id_;
  message.twist = twist_camera;
  return writer_.Write(message);
}

}  // namespace vsplan::robot
