#pragma once
// Seeded, deterministic MSAC (RANSAC with truncated quadratic scoring,
// Torr & Zisserman 2000). The same seed and data give the same model.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace vsplan {

struct RansacOptions {
  double threshold = 1.0;  // inlier threshold, in the residual's unit
  double confidence = 0.999;
  int max_iterations = 1000;
  std::uint64_t seed = 0;
};

template <class Model>
struct RansacResult {
  Model model;
  std::vector<bool> inliers;
  int num_inliers = 0;
  int iterations = 0;
};

// Number of draws so that an all-inlier sample was seen with `confidence`.
inline int RansacIterationsNeeded(double inlier_ratio, int sample_size, double confidence) {
  const double p_good_sample = std::pow(inlier_ratio, sample_size);
  if (p_good_sample >= 1.0 - 1e-12) return 1;
  if (p_good_sample <= 1e-12) return std::numeric_limits<int>::max();
  const double draws = std::ceil(std::log(1.0 - confidence) / std::log1p(-p_good_sample));
  return draws >= static_cast<double>(std::numeric_limits<int>::max()) ? std::numeric_limits<int>::max()
                                                                       : static_cast<int>(draws);
}

// `solve(indices)` returns candidate models (a minimal solver may give several)
// from sample_size or more correspondences (least squares beyond the minimum);
// `residual(model, i)` the residual of correspondence i. When num_points ==
// sample_size the one sample is all points. No sample is drawn after the
// first once `deadline` has passed.
template <class Model, class Solve, class Residual>
std::optional<RansacResult<Model>> Ransac(
    int num_points, int sample_size, const Solve& solve, const Residual& residual, const RansacOptions& options,
    const std::optional<std::chrono::steady_clock::time_point>& deadline = std::nullopt) {
  if (num_points < sample_size) return std::nullopt;
  std::mt19937_64 rng(options.seed);
  std::vector<int> indices(num_points);
  for (int i = 0; i < num_points; ++i) indices[i] = i;
  const double threshold_squared = options.threshold * options.threshold;
  double best_score = std::numeric_limits<double>::infinity();
  std::optional<RansacResult<Model>> best;
  int needed = num_points == sample_size ? 1 : options.max_iterations;
  // Scores a hypothesis (MSAC); true when it became the best.
  const auto consider = [&](const Model& model) {
    double score = 0.0;
    RansacResult<Model> candidate{model, std::vector<bool>(num_points, false), 0, 0};
    for (int i = 0; i < num_points && score < best_score; ++i) {
      const double r = residual(model, i);
      const double r2 = std::isfinite(r) ? r * r : threshold_squared;
      score += std::min(r2, threshold_squared);
      if (r2 < threshold_squared) {
        candidate.inliers[i] = true;
        ++candidate.num_inliers;
      }
    }
    if (!(score < best_score)) return false;
    best_score = score;
    best = std::move(candidate);
    const double ratio = static_cast<double>(best->num_inliers) / num_points;
    needed = std::max(1, RansacIterationsNeeded(ratio, sample_size, options.confidence));
    return true;
  };
  const auto out_of_time = [&] { return deadline && std::chrono::steady_clock::now() >= *deadline; };
  int iteration = 0;
  for (; iteration < std::min(needed, options.max_iterations) && !(iteration > 0 && out_of_time()); ++iteration) {
    // Partial Fisher–Yates shuffle: the first sample_size entries are the sample.
    for (int k = 0; k < sample_size; ++k) {
      std::uniform_int_distribution<int> pick(k, num_points - 1);
      std::swap(indices[k], indices[pick(rng)]);
    }
    bool improved = false;
    for (const Model& model : solve(std::vector<int>(indices.begin(), indices.begin() + sample_size))) {
      improved = consider(model) || improved;
    }
    // Local optimization (LO-RANSAC, Chum et al. 2003): least-squares fits on
    // the new best's inliers compete like any other hypothesis.
    for (int round = 0; improved && round < 4 && best->num_inliers > sample_size; ++round) {
      std::vector<int> inlier_indices;
      for (int i = 0; i < num_points; ++i) {
        if (best->inliers[i]) inlier_indices.push_back(i);
      }
      improved = false;
      for (const Model& model : solve(inlier_indices)) improved = consider(model) || improved;
    }
  }
  if (best) best->iterations = iteration;
  return best;
}

}  // namespace vsplan
