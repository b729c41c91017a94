#include "solver_lock.h"

namespace vsplan {

std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

std::mutex& CsdpMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace vsplan
