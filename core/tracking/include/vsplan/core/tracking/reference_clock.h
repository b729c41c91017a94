#pragma once
// The clock of an execution: the time law w = 1 - e^(-lambda1 t) of
// Shen–Chesi (42) that the service streams to a robot (DDS TrackingReference),
// and how a robot advances the last reference it received to its own
// control instant.
//
// Thread-safety: pure functions.

namespace vsplan {

struct ReferenceClock {
  double t_s = 0.0;            // since the start of the execution
  double w = 0.0;              // the path parameter at t_s
  double lambda1_per_s = 0.5;  // Shen–Chesi (42)
  double lambda2_per_s = 2.0;  // Shen–Chesi (43)
  bool final = false;          // w is 1: regulate to s_p(1), no feed-forward
};

// Once 1 - w is this small the execution's clock snaps to w = 1 and says
// final (the remaining 0.1 % of the path is left to the feedback).
inline constexpr double kDefaultFinalGap = 1e-3;

// The clock at t_s under (42): final (w = 1) once 1 - w <= final_gap.
// Preconditions: lambda1 > 0, final_gap in [0, 1).
ReferenceClock ClockAt(double t_s, double lambda1_per_s, double lambda2_per_s, double final_gap = kDefaultFinalGap);

// The reference advanced by dt_s >= 0: t + dt and, unless final,
// w(t + dt) = 1 - (1 - w) e^(-lambda1 dt), exact under (42) whatever the
// reference's own w.
ReferenceClock AdvanceClock(const ReferenceClock& clock, double dt_s);

}  // namespace vsplan
