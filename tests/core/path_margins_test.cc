// Path margins from the polynomials against dense sampling of the path
// itself (the camera projection and the pose, not the polynomials).

#include "vsplan/core/path_margins.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "vsplan/core/rotation.h"

namespace vsplan {
namespace {

constexpr int kSamples = 10000;
// Sampling can only miss the minimum (never undercut it): the certified value
// is at most the sampled one, and the sampling grid of 1e-4 misses a smooth
// minimum by O(1e-8) of its curvature.
constexpr double kSamplingTolerance = 1e-6;

CameraPath RandomPath(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  const Eigen::Matrix3d R = ExpSO3(Eigen::Vector3d(u(rng), u(rng), 3 * u(rng)));
  const Eigen::Vector3d t(u(rng), u(rng), u(rng));
  return CameraPath(R, t, 2, 3, {Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng))},
                    {Eigen::Vector3d(u(rng), u(rng), u(rng)), Eigen::Vector3d(u(rng), u(rng), u(rng))});
}

template <class F>
PathMargin SampledMinimum(const F& f) {
  PathMargin best{f(0.0), 0.0};
  for (int i = 1; i <= kSamples; ++i) {
    const double w = static_cast<double>(i) / kSamples;
    const double value = f(w);
    if (value < best.value) best = {value, w};
  }
  return best;
}

void ExpectMatchesSampling(const PathMargin& certified, const PathMargin& sampled, double scale) {
  EXPECT_LE(certified.value, sampled.value + 1e-12 * scale);
  EXPECT_GE(certified.value, sampled.value - kSamplingTolerance * scale);
}

TEST(PathMargins, DepthImageObstacleAndWorkspaceAreTheExactMinimaOverThePath) {
  std::mt19937_64 rng(21);
  const UnifiedCamera camera(CameraIntrinsics{500, 480, 320, 240, 0.5, 0.0, 640, 480, 0});
  std::uniform_real_distribution<double> lateral(-0.3, 0.3), depth(0.8, 1.5);
  for (int trial = 0; trial < 100; ++trial) {
    const CameraPath path = RandomPath(rng);
    const Eigen::Vector3d h(lateral(rng), lateral(rng), depth(rng));
    const auto point_in_camera = [&](double w) {
      return Eigen::Vector3d(path.R_initial_camera(w).transpose() * (h - path.t_initial_camera(w)));
    };
    ExpectMatchesSampling(DepthMargin(path, h), SampledMinimum([&](double w) { return point_in_camera(w).z(); }), 1.0);
    ASSERT_GT(DepthMargin(path, h).value, 0.0);
    const auto border_distance = [&](double w) {
      const Eigen::Vector2d pixel = *camera.Project(point_in_camera(w));
      return std::min({pixel.x(), 639.0 - pixel.x(), pixel.y(), 479.0 - pixel.y()});
    };
    ExpectMatchesSampling(PinholeImageMargin(path, camera, h), SampledMinimum(border_distance), 640.0);
    const Eigen::Vector3d obstacle(lateral(rng), lateral(rng), 0.5 * lateral(rng));
    ExpectMatchesSampling(ObstacleMargin(path, obstacle, 0.05),
                          SampledMinimum([&](double w) { return (path.t_initial_camera(w) - obstacle).norm() - 0.05; }),
                          1.0);
    const Eigen::Vector3d normal = Eigen::Vector3d(lateral(rng), 1.0, lateral(rng)).normalized();
    ExpectMatchesSampling(WorkspaceMargin(path, normal, -0.2),
                          SampledMinimum([&](double w) { return normal.dot(path.t_initial_camera(w)) + 0.2; }), 1.0);
  }
}

TEST(PathMargins, RatioMinimumOfAKnownFunction) {
  // ((w - 0.3)^2 + 1) / (1 + w): the derivative's numerator
  // 2 (w - 0.3)(1 + w) - ((w - 0.3)^2 + 1) = w^2 + 2 w - 1.69 vanishes at
  // w* = -1 + sqrt(2.69), inside [0, 1], where the ratio is smallest.
  const Polynomial numerator(std::vector<double>{1.09, -0.6, 1.0});
  const Polynomial denominator(std::vector<double>{1.0, 1.0});
  const double w_star = -1.0 + std::sqrt(2.69);
  const double expected = ((w_star - 0.3) * (w_star - 0.3) + 1.0) / (1.0 + w_star);
  const PathMargin minimum = MinimumOfRatio(numerator, denominator);
  EXPECT_NEAR(minimum.w, w_star, 1e-12);
  EXPECT_NEAR(minimum.value, expected, 1e-14);
}

}  // namespace
}  // namespace vsplan
