// Estimation speed: vsplan's linear and refined pipelines beside OpenCV's
// findEssentialMat + recoverPose on the same correspondences, in one run.
//   build/tests/bench/vsplan_estimation_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
// Results and the command that produced them: tests/bench/RESULTS.md.

#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <vector>

#include "vsplan/core/estimation/pose_estimation.h"
#include "vsplan/core/sim/synthetic_scene.h"

namespace vsplan {
namespace {

// A scene of `num_points` points, 0.5 px of noise: general (non-planar), or
// planar (with fewer than eight points the plane's linear fits are then
// refined on the transfer error too).
EstimationProblem SceneWithPoints(int num_points, bool planar = false) {
  RandomSceneOptions options;
  options.min_points = num_points;
  options.max_points = num_points;
  options.planar_probability = planar ? 1.0 : 0.0;
  options.max_focal_error = 0.0;
  SyntheticScene scene = GenerateRandomScene(42 + num_points, options);
  scene.noise = {NoiseDistribution::kGaussian, 0.5, 7};
  return RenderEstimationProblem(scene).value();
}

void BM_Estimate(benchmark::State& state, bool refine, bool planar = false) {
  const EstimationProblem problem = SceneWithPoints(static_cast<int>(state.range(0)), planar);
  EstimationOptions options;
  options.refine = refine;
  int iterations = 0;
  for (auto _ : state) {
    auto estimate = EstimateRelativePose(problem, options);
    if (!estimate.ok()) state.SkipWithError(estimate.error().message.c_str());
    iterations = estimate.ok() ? estimate->refinement_iterations : 0;
    benchmark::DoNotOptimize(estimate);
  }
  state.counters["lm_iterations"] = iterations;
}

void BM_EstimateLinear(benchmark::State& state) { BM_Estimate(state, false); }
void BM_EstimateRefined(benchmark::State& state) { BM_Estimate(state, true); }
void BM_EstimateRefinedPlane(benchmark::State& state) { BM_Estimate(state, true, true); }

// OpenCV's pipeline alone: five-point RANSAC and cheirality on the points
// lifted to the virtual plane (the lifting is included, as in ours).
void BM_OpenCvEssentialRecoverPose(benchmark::State& state) {
  const EstimationProblem problem = SceneWithPoints(static_cast<int>(state.range(0)));
  const UnifiedCamera camera(problem.camera);
  const cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  for (auto _ : state) {
    std::vector<cv::Point2d> initial, desired;
    for (size_t i = 0; i < problem.pixels_initial.size(); ++i) {
      const auto a = camera.LiftToVirtualPlane(problem.pixels_initial[i]);
      const auto b = camera.LiftToVirtualPlane(problem.pixels_desired[i]);
      if (!a || !b) continue;
      initial.emplace_back(a->x(), a->y());
      desired.emplace_back(b->x(), b->y());
    }
    cv::Mat mask, R, t;
    const cv::Mat E = cv::findEssentialMat(desired, initial, K, cv::RANSAC, 0.999, 4.0 / problem.camera.fx, mask);
    cv::recoverPose(E.rowRange(0, 3), desired, initial, K, R, t, mask);
    benchmark::DoNotOptimize(R);
  }
}

BENCHMARK(BM_EstimateLinear)->Arg(9)->Arg(50)->Arg(200)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimateRefined)->Arg(9)->Arg(50)->Arg(200)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimateRefinedPlane)->Arg(5)->Arg(7)->Arg(9)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenCvEssentialRecoverPose)->Arg(9)->Arg(50)->Arg(200)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace vsplan

BENCHMARK_MAIN();
