#pragma once
// A small Levenberg–Marquardt driver (Nocedal & Wright §10.3; Marquardt's
// diagonal scaling). The problem supplies the linear algebra:
//   double Cost(const State&)                        sum of squared residuals
//   std::optional<Step> SolveStep(const State&, double damping)
//   State Apply(const State&, const Step&)
//   double StepNorm(const Step&), double StateNorm(const State&)
// A step is accepted only when it lowers the cost, so the result is never
// worse than the start; past `deadline` no further step is taken.

#include <chrono>
#include <cmath>
#include <optional>

namespace vsplan::internal {

struct LmReport {
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
};

using Deadline = std::optional<std::chrono::steady_clock::time_point>;

template <class Problem, class State>
LmReport MinimizeLevenbergMarquardt(const Problem& problem, State* state, int max_iterations,
                                    const Deadline& deadline = std::nullopt) {
  constexpr double kInitialDamping = 1e-4;
  // A relative decrease of 1e-9 is far below any pixel noise: further
  // iterations only polish digits (and weak geometry has long flat valleys).
  constexpr double kRelativeCostTolerance = 1e-9;
  constexpr double kRelativeStepTolerance = 1e-10;
  LmReport report;
  double cost = problem.Cost(*state);
  report.initial_cost = cost;
  double damping = kInitialDamping;
  double growth = 2.0;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    if (deadline && std::chrono::steady_clock::now() >= *deadline) break;
    report.iterations = iteration + 1;
    const auto step = problem.SolveStep(*state, damping);
    if (!step) {
      damping *= 10.0;
      if (damping > 1e12) break;
      continue;
    }
    State candidate = problem.Apply(*state, *step);
    const double candidate_cost = problem.Cost(candidate);
    if (std::isfinite(candidate_cost) && candidate_cost < cost) {
      const double decrease = cost - candidate_cost;
      *state = std::move(candidate);
      cost = candidate_cost;
      damping = std::max(damping / 3.0, 1e-12);
      growth = 2.0;
      if (decrease <= kRelativeCostTolerance * cost ||
          problem.StepNorm(*step) <= kRelativeStepTolerance * (problem.StateNorm(*state) + 1e-300)) {
        break;
      }
    } else {
      // Nielsen's growth (Madsen, Nielsen & Tingleff 2004 §3.1): gentle after
      // an accepted step, doubling on consecutive rejections.
      damping *= growth;
      growth *= 2.0;
      if (damping > 1e12) break;
    }
  }
  report.final_cost = cost;
  return report;
}

}  // namespace vsplan::internal
