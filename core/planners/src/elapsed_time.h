#pragma once
// Wall-clock time of the planners' budgets and reported timings.

#include <chrono>

namespace vsplan {

using SteadyClock = std::chrono::steady_clock;

inline double MillisecondsSince(SteadyClock::time_point start) {
  return std::chrono::duration<double, std::milli>(SteadyClock::now() - start).count();
}

}  // namespace vsplan
