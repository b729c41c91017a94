#include "vsplan/core/tracking/reference_clock.h"

#include <cmath>

#include "vsplan/core/base/result.h"

namespace vsplan {

ReferenceClock ClockAt(double t_s, double lambda1_per_s, double lambda2_per_s, double final_gap) {
  VSPLAN_CHECK(lambda1_per_s > 0.0 && final_gap >= 0.0 && final_gap < 1.0);
  const double remaining = std::exp(-lambda1_per_s * t_s);  // 1 - w
  const bool final = remaining <= final_gap;
  return ReferenceClock{t_s, final ? 1.0 : 1.0 - remaining, lambda1_per_s, lambda2_per_s, final};
}

ReferenceClock AdvanceClock(const ReferenceClock& clock, double dt_s) {
  VSPLAN_CHECK(dt_s >= 0.0);
  ReferenceClock advanced = clock;
  advanced.t_s += dt_s;
  if (!clock.final) advanced.w = 1.0 - (1.0 - clock.w) * std::exp(-clock.lambda1_per_s * dt_s);
  return advanced;
}

}  // namespace vsplan
