// vsplan-robot's ROS 2 output seen by a plain DDS subscriber of another
// process, built from ROS 2's message definitions alone
// (ros2_geometry_msgs.idl here, not the robot's IDL): the topic and type
// names are ROS 2's ("rt/<name>", "geometry_msgs::msg::dds_::TwistStamped_",
// read from the robot's DCPSPublication), DDS matches the types, and the
// serialized samples are ROS 2's plain little-endian CDR, decoded here byte
// by byte:
//   0   encapsulation 00 01 00 00 (CDR_LE)
//   4   int32 header.stamp.sec
//   8   uint32 header.stamp.nanosec
//   12  uint32 length of header.frame_id (with its NUL), then the characters
//   ... padding to 8 bytes, then float64 linear.x, .y, .z, angular.x, .y, .z
// (offsets after the 4-byte encapsulation are aligned to the size of each
// primitive, as CDR does).
//
// Loopback configuration in code, domain id of its own; this binary links
// Cyclone DDS and GoogleTest only.

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "ros2_geometry_msgs.h"

namespace {

constexpr dds_domainid_t kDomain = 46;
const char* const kLoopback =
    "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\" multicast=\"false\"/>"
    "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto"
    "</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers><Peer Address=\"127.0.0.1\"/>"
    "</Peers></Discovery></Domain></CycloneDDS>";
const char* const kTopic = "rt/ros2_test_robot/cmd_camvel";

struct DecodedTwist {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  std::string frame_id;
  double values[6] = {0, 0, 0, 0, 0, 0};
};

template <class T>
T ReadAt(const std::vector<unsigned char>& bytes, std::size_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));  // little-endian host
  return value;
}

// The CDR layout above, checked as it is read.
DecodedTwist DecodeCdr(const std::vector<unsigned char>& bytes) {
  DecodedTwist twist;
  EXPECT_GE(bytes.size(), 16u);
  EXPECT_EQ(bytes[0], 0x00);
  EXPECT_EQ(bytes[1], 0x01);   // CDR_LE: plain (XCDR1) little-endian CDR
  const std::size_t base = 4;  // alignment is relative to the data after the encapsulation
  twist.sec = ReadAt<std::int32_t>(bytes, base + 0);
  twist.nanosec = ReadAt<std::uint32_t>(bytes, base + 4);
  const std::uint32_t length = ReadAt<std::uint32_t>(bytes, base + 8);
  EXPECT_GE(length, 1u);
  EXPECT_EQ(bytes[base + 12 + length - 1], 0) << "frame_id is NUL-terminated";
  twist.frame_id.assign(reinterpret_cast<const char*>(bytes.data() + base + 12), length - 1);
  std::size_t offset = 12 + length;
  offset = (offset + 7) / 8 * 8;
  EXPECT_EQ(bytes.size(), base + offset + 6 * sizeof(double));
  for (int i = 0; i < 6; ++i) twist.values[i] = ReadAt<double>(bytes, base + offset + 8 * i);
  return twist;
}

bool WaitFor(const std::function<bool()>& condition, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return condition();
}

// A plan for the robot to track, made with the vsplan CLI.
std::filesystem::path MakePlan(const std::filesystem::path& directory) {
  const std::string scenario = std::string(VSPLAN_TEST_DATA_DIR) + "/scenarios/pinhole-visibility.json";
  const std::string request = (directory / "request.json").string();
  const std::string plan = (directory / "plan.json").string();
  const std::string command = std::string(VSPLAN_CLI_PATH) + " synth " + scenario + " > " + request + " && " +
                              VSPLAN_CLI_PATH + " plan " + request + " --out " + plan;
  EXPECT_EQ(std::system(command.c_str()), 0);
  return plan;
}

pid_t StartRobot(const std::filesystem::path& plan) {
  const std::string scenario = std::string(VSPLAN_TEST_DATA_DIR) + "/scenarios/pinhole-visibility.json";
  const std::vector<std::string> argv = {VSPLAN_ROBOT_PATH,
                                         "--sim",
                                         scenario,
                                         "--plan",
                                         plan.string(),
                                         "--realtime",
                                         "--dds-loopback",
                                         "--domain-id",
                                         std::to_string(kDomain),
                                         "--ros-topic",
                                         "/ros2_test_robot/cmd_camvel"};
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

TEST(Ros2TwistTest, APlainDdsSubscriberReadsTwistStampedAsRos2DefinesIt) {
  const std::filesystem::path directory =
      std::filesystem::temp_directory_path() / ("vsplan-ros2-test-" + std::to_string(getpid()));
  std::filesystem::create_directories(directory);
  const std::filesystem::path plan = MakePlan(directory);

  const dds_entity_t domain = dds_create_domain(kDomain, kLoopback);
  ASSERT_GT(domain, 0) << dds_strretcode(domain);
  const dds_entity_t participant = dds_create_participant(kDomain, nullptr, nullptr);
  ASSERT_GT(participant, 0) << dds_strretcode(participant);
  const dds_entity_t topic =
      dds_create_topic(participant, &geometry_msgs_msg_dds__TwistStamped__desc, kTopic, nullptr, nullptr);
  ASSERT_GT(topic, 0) << dds_strretcode(topic);
  // ROS 2's default subscription QoS: reliable, volatile, keep last 10.
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t raw_reader = dds_create_reader(participant, topic, qos, nullptr);
  const dds_entity_t typed_reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(raw_reader, 0);
  ASSERT_GT(typed_reader, 0);
  const dds_entity_t publications = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  ASSERT_GT(publications, 0);

  const pid_t robot = StartRobot(plan);
  ASSERT_GT(robot, 0);
  // Killed however the test ends.
  struct Reaper {
    pid_t pid;
    ~Reaper() {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  } reaper{robot};

  // The robot's writer as discovery describes it.
  bool seen = false;
  std::string type_name;
  ASSERT_TRUE(WaitFor(
      [&] {
        void* samples[8] = {nullptr};
        dds_sample_info_t infos[8];
        const int n = dds_take(publications, samples, infos, 8, 8);
        for (int i = 0; i < n; ++i) {
          const auto* endpoint = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
          if (infos[i].valid_data && std::string(endpoint->topic_name) == kTopic) {
            seen = true;
            type_name = endpoint->type_name;
          }
        }
        if (n > 0) dds_return_loan(publications, samples, n);
        return seen;
      },
      15.0));
  EXPECT_EQ(type_name, "geometry_msgs::msg::dds_::TwistStamped_");
  dds_subscription_matched_status_t matched{};
  ASSERT_TRUE(WaitFor(
      [&] { return dds_get_subscription_matched_status(raw_reader, &matched) == 0 && matched.current_count == 1; },
      10.0))
      << "DDS did not match the ROS 2 type with the robot's";

  // Serialized samples, decoded by hand.
  std::vector<DecodedTwist> decoded;
  ASSERT_TRUE(WaitFor(
      [&] {
        ddsi_serdata* data[4] = {nullptr};
        dds_sample_info_t infos[4];
        const int n = dds_takecdr(raw_reader, data, 4, infos, DDS_ANY_STATE);
        for (int i = 0; i < n; ++i) {
          if (infos[i].valid_data) {
            std::vector<unsigned char> bytes(ddsi_serdata_size(data[i]));
            ddsi_serdata_to_ser(data[i], 0, bytes.size(), bytes.data());
            decoded.push_back(DecodeCdr(bytes));
          }
          ddsi_serdata_unref(data[i]);
        }
        return decoded.size() >= 20;
      },
      20.0));
  // The same samples through the ROS 2 definitions' generated type.
  std::vector<DecodedTwist> typed;
  WaitFor(
      [&] {
        void* samples[16] = {nullptr};
        dds_sample_info_t infos[16];
        const int n = dds_take(typed_reader, samples, infos, 16, 16);
        for (int i = 0; i < n; ++i) {
          if (!infos[i].valid_data) continue;
          const auto* s = static_cast<const geometry_msgs_msg_dds__TwistStamped_*>(samples[i]);
          DecodedTwist t{s->header.stamp.sec,
                         s->header.stamp.nanosec,
                         s->header.frame_id,
                         {s->twist.linear.x, s->twist.linear.y, s->twist.linear.z, s->twist.angular.x,
                          s->twist.angular.y, s->twist.angular.z}};
          typed.push_back(t);
        }
        if (n > 0) dds_return_loan(typed_reader, samples, n);
        return typed.size() >= decoded.size();
      },
      5.0);
  dds_delete(participant);
  dds_delete(domain);

  const double now_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  bool some_motion = false;
  for (const DecodedTwist& d : decoded) {
    EXPECT_EQ(d.frame_id, "camera_optical_frame");
    EXPECT_LT(d.nanosec, 1000000000u);
    EXPECT_NEAR(d.sec + 1e-9 * d.nanosec, now_s, 60.0);  // wall-clock stamps
    for (const double v : d.values) EXPECT_TRUE(std::isfinite(v));
    EXPECT_LE(std::hypot(d.values[0], d.values[1], d.values[2]), 1.0 + 1e-12);  // the robot's saturation
    EXPECT_LE(std::hypot(d.values[3], d.values[4], d.values[5]), 0.5 * M_PI + 1e-12);
    some_motion = some_motion || std::hypot(d.values[0], d.values[1], d.values[2]) > 1e-3;
  }
  EXPECT_TRUE(some_motion);
  // Byte decoding and the generated type agree sample by sample (matched by
  // stamp: the typed reader keeps the last 10 only).
  int compared = 0;
  for (const DecodedTwist& t : typed) {
    for (const DecodedTwist& d : decoded) {
      if (d.sec != t.sec || d.nanosec != t.nanosec) continue;
      ++compared;
      EXPECT_EQ(t.frame_id, d.frame_id);
      for (int k = 0; k < 6; ++k) EXPECT_EQ(t.values[k], d.values[k]);
    }
  }
  EXPECT_GE(compared, 5);
}

}  // namespace
