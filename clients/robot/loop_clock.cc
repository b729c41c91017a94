#include "loop_clock.h"

#include <thread>

namespace vsplan::robot {

double SteadyClock::NowS() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void SteadyClock::SleepUntil(double time_s) {
  std::this_thread::sleep_until(
      start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(time_s)));
}

}  // namespace vsplan::robot
