#include "vsplan/api/flag_argument.h"

namespace vsplan::api {

std::variant<FlagArgument, std::string> ReadFlagArgument(int argc, char** argv, int* index) {
  std::string argument = argv[*index];
  if (argument.rfind("--", 0) != 0) return "unexpected argument " + argument;
  FlagArgument read;
  if (const size_t equals = argument.find('='); equals != std::string::npos) {
    read.value = argument.substr(equals + 1);
    argument = argument.substr(0, equals);
  } else if (*index + 1 < argc) {
    read.value = argv[++*index];
  } else {
    return argument + " needs a value";
  }
  read.flag = argument;
  read.name = argument.substr(2);
  return read;
}

}  // namespace vsplan::api
