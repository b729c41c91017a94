#include "vsplan/dds/messages.h"

#include <dds/dds.h>

#include <cctype>

namespace vsplan::dds {

std::string Ros2TopicName(const std::string& ros_name) {
  return "rt/" + (ros_name.empty() || ros_name.front() != '/' ? ros_name : ros_name.substr(1));
}

std::string Ros2NameToken(const std::string& robot_id) {
  std::string token;
  for (const char c : robot_id) token += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_';
  if (token.empty() || std::isdigit(static_cast<unsigned char>(token.front()))) token = "_" + token;
  return token;
}

std::int64_t NowNs() { return dds_time(); }

}  // namespace vsplan::dds
