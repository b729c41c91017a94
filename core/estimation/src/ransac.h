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

// Number of distinct samples C(n, k), or `limit` + 1 when there are more.
inline long long DistinctSamples(int n, int k, long long limit) {
  long long count = 1;
  for (int j = 1; j <= k; ++j) {
    count = count * (n - k + j) / j;  // C(n - k + j, j), exact at every step
    if (count > limit) return limit + 1;
  }
  return count;
}

// Every k-subset of {0, ..., n - 1}, lexicographic, one after another.
inline std::vector<int> AllSamples(int n, int k) {
  std::vector<int> samples;
  std::vector<int> subset(k);
  for (int j = 0; j < k; ++j) subset[j] = j;
  while (true) {
    samples.insert(samples.end(), subset.begin(), subset.end());
    int j = k - 1;
    while (j >= 0 && subset[j] == n - k + j) --j;
    if (j < 0) return samples;
    ++subset[j];
    for (int m = j + 1; m < k; ++m) subset[m] = subset[m - 1] + 1;
  }
}

// Samples are enumerated only up to this many: listing and permuting them
// costs about as much as a few solver calls, and past it draws with
// replacement rarely repeat anyway.
inline constexpr int kMaxEnumeratedSamples = 256;

// Draws minimal samples. When the distinct samples are no more than the
// draws allowed, they are drawn without replacement (a seeded permutation of
// all of them): with few correspondences, drawing with replacement repeats
// samples (nine eight-point samples of nine points) and the stopping rule,
// computed for independent draws, keeps asking for more; without
// replacement the confidence only grows and the draws end at the last
// distinct sample (exhaustive search). Otherwise a partial Fisher–Yates
// shuffle draws each sample independently.
class SampleDrawer {
 public:
  SampleDrawer(int num_points, int sample_size, int max_draws, std::uint64_t seed)
      : sample_size_(sample_size), rng_(seed), indices_(num_points), sample_(sample_size) {
    for (int i = 0; i < num_points; ++i) indices_[i] = i;
    const int limit = std::min(max_draws, kMaxEnumeratedSamples);
    const long long distinct = DistinctSamples(num_points, sample_size, limit);
    if (distinct <= limit) {
      distinct_ = static_cast<int>(distinct);
      all_ = AllSamples(num_points, sample_size);
      order_.resize(distinct_);
      for (int s = 0; s < distinct_; ++s) order_[s] = s;
      std::shuffle(order_.begin(), order_.end(), rng_);
    }
  }
  // The number of samples there are, when they are enumerated; else none.
  std::optional<int> Distinct() const { return all_.empty() ? std::nullopt : std::optional<int>(distinct_); }
  // The sample of draw `draw` (0-based, draws in order).
  const std::vector<int>& Draw(int draw) {
    if (!all_.empty()) {
      const int* first = all_.data() + static_cast<size_t>(order_[draw]) * sample_size_;
      sample_.assign(first, first + sample_size_);
      return sample_;
    }
    const int n = static_cast<int>(indices_.size());
    for (int k = 0; k < sample_size_; ++k) {
      std::uniform_int_distribution<int> pick(k, n - 1);
      std::swap(indices_[k], indices_[pick(rng_)]);
    }
    sample_.assign(indices_.begin(), indices_.begin() + sample_size_);
    return sample_;
  }

 private:
  int sample_size_;
  std::mt19937_64 rng_;
  std::vector<int> indices_;
  std::vector<int> sample_;
  std::vector<int> all_;    // every sample, sample_size_ indices each, when enumerated
  std::vector<int> order_;  // the seeded order they are drawn in
  int distinct_ = 0;
};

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
  SampleDrawer drawer(num_points, sample_size, options.max_iterations, options.seed);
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
  // Enumerated samples are all drawn (an exhaustive search); random ones
  // until the stopping rule or the cap.
  const std::optional<int> distinct = drawer.Distinct();
  const auto draws_left = [&](int drawn) {
    return drawn < (distinct ? *distinct : std::min(needed, options.max_iterations));
  };
  const auto out_of_time = [&] { return deadline && std::chrono::steady_clock::now() >= *deadline; };
  int iteration = 0;
  for (; draws_left(iteration) && !(iteration > 0 && out_of_time()); ++iteration) {
    bool improved = false;
    for (const Model& model : solve(drawer.Draw(iteration))) {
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
