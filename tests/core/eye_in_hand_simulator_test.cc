// The eye-in-hand simulator: the exponential map against closed-form screw
// motions and fine integration; what it measures and with which noise.

#include "vsplan/core/sim/eye_in_hand_simulator.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "vsplan/core/geometry/rotation.h"

namespace vsplan {
namespace {

constexpr double kRounding = 1e-14;

CameraIntrinsics Pinhole() { return CameraIntrinsics{500.0, 500.0, 319.5, 239.5, 0.0, 0.0, 640, 480, 0.0}; }

TEST(MoveByTwistTest, ScrewAboutTheOpticalAxisIsClosedForm) {
  // v = (0, 0, 0.2) m/s and omega = (0, 0, 0.5) rad/s for 2 s: a screw along
  // and about z: 1 rad about z, 0.4 m forward.
  const MotionPose moved = MoveByTwist(MotionPose{}, CameraTwist{{0.0, 0.0, 0.2}, {0.0, 0.0, 0.5}}, 2.0);
  EXPECT_LT((moved.R_initial_camera - Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix()).norm(),
            kRounding);
  EXPECT_LT((moved.t_initial_camera - Eigen::Vector3d(0.0, 0.0, 0.4)).norm(), kRounding);
}

TEST(MoveByTwistTest, LateralVelocityWhileTurningDrawsACircle) {
  // v = (r omega, 0, 0) with omega about y: the centre moves on a circle of
  // radius r in the x-z plane of the initial frame; after half a turn it is
  // 2 r behind its start.
  const double r = 0.3, omega = 0.7, tau = std::numbers::pi / omega;
  const MotionPose moved = MoveByTwist(MotionPose{}, CameraTwist{{r * omega, 0.0, 0.0}, {0.0, omega, 0.0}}, tau);
  // x(s) = r sin(omega s), z(s) = r (cos(omega s) - 1) for rotation about +y.
  EXPECT_LT((moved.t_initial_camera - Eigen::Vector3d(0.0, 0.0, -2.0 * r)).norm(), 1e-13);
}

TEST(MoveByTwistTest, MatchesFineIntegrationAndComposes) {
  std::mt19937_64 rng(21);
  std::normal_distribution<double> normal;
  const CameraTwist twist{{normal(rng), normal(rng), normal(rng)}, {normal(rng), normal(rng), normal(rng)}};
  const MotionPose start{ExpSO3(Eigen::Vector3d(0.3, -0.2, 0.1)), Eigen::Vector3d(0.1, 0.2, -0.3)};
  const double tau = 0.8;
  const MotionPose exact = MoveByTwist(start, twist, tau);
  // Two halves of a held twist are the whole (one-parameter subgroup).
  const MotionPose halves = MoveByTwist(MoveByTwist(start, twist, tau / 2), twist, tau / 2);
  EXPECT_LT((exact.R_initial_camera - halves.R_initial_camera).norm(), kRounding);
  EXPECT_LT((exact.t_initial_camera - halves.t_initial_camera).norm(), kRounding);
  // Midpoint integration of dR/ds = R [omega]x, dt/ds = R v with 1e5 steps:
  // error O(h^2) ~ 1e-10.
  Eigen::Matrix3d R = start.R_initial_camera;
  Eigen::Vector3d t = start.t_initial_camera;
  const int steps = 100000;
  const double h = tau / steps;
  for (int k = 0; k < steps; ++k) {
    const Eigen::Matrix3d R_mid = R * ExpSO3(0.5 * h * twist.angular_camera_radps);
    t += h * R_mid * twist.linear_camera_mps;
    R = R * ExpSO3(h * twist.angular_camera_radps);
  }
  EXPECT_LT((exact.R_initial_camera - R).norm(), 1e-9);
  EXPECT_LT((exact.t_initial_camera - t).norm(), 1e-9);
}

TEST(EyeInHandSimulatorTest, MeasuresOnlyPointsInTheImageAndOutsideTheDeadZone) {
  CameraIntrinsics camera = Pinhole();
  camera.dead_zone_radius_px = 20.0;
  // In view; behind the camera; beyond the right edge (u = 319.5 + 500 = 819.5);
  // inside the dead zone (at the principal point).
  EyeInHandSimulator sim(camera, {{0.1, 0.05, 1.0}, {0.0, 0.0, -1.0}, {1.0, 0.0, 1.0}, {0.0, 0.0, 2.0}}, PixelNoise{});
  const CameraView view = sim.Observe();
  ASSERT_EQ(view.pixels.size(), 4u);
  ASSERT_TRUE(view.pixels[0].has_value());
  EXPECT_LT((*view.pixels[0] - Eigen::Vector2d(369.5, 264.5)).norm(), 1e-12);
  EXPECT_FALSE(view.pixels[1].has_value());
  EXPECT_FALSE(view.pixels[2].has_value());
  EXPECT_FALSE(view.pixels[3].has_value());
  // After a quarter turn about the optical axis the camera sees point 0 at
  // (x, y) -> (y, -x) = (0.05, -0.1).
  sim.Apply(CameraTwist{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.5 * std::numbers::pi}}, 1.0);
  EXPECT_DOUBLE_EQ(sim.time_s(), 1.0);
  const CameraView turned = sim.Observe();
  ASSERT_TRUE(turned.pixels[0].has_value());
  EXPECT_LT((*turned.pixels[0] - Eigen::Vector2d(319.5 + 25.0, 239.5 - 50.0)).norm(), 1e-9);
}

TEST(EyeInHandSimulatorTest, NoiseIsSeededWithTheRequestedSpread) {
  const std::vector<Eigen::Vector3d> points(50, Eigen::Vector3d(0.05, -0.05, 1.0));
  const PixelNoise gaussian{NoiseDistribution::kGaussian, 0.5, 7};
  EyeInHandSimulator a(Pinhole(), points, gaussian), b(Pinhole(), points, gaussian);
  const Eigen::Vector2d truth(344.5, 214.5);
  double sum = 0.0, sum_squared = 0.0;
  int count = 0;
  for (int k = 0; k < 200; ++k) {
    const CameraView va = a.Observe(), vb = b.Observe();
    for (std::size_t j = 0; j < points.size(); ++j) {
      EXPECT_EQ(*va.pixels[j], *vb.pixels[j]);  // same seed, same draws
      const Eigen::Vector2d d = *va.pixels[j] - truth;
      sum += d.x() + d.y();
      sum_squared += d.squaredNorm();
      count += 2;
    }
  }
  // 20000 draws: the sample sigma is within 2 % of 0.5, the mean within 0.02.
  EXPECT_NEAR(std::sqrt(sum_squared / count), 0.5, 0.01);
  EXPECT_NEAR(sum / count, 0.0, 0.02);

  EyeInHandSimulator uniform(Pinhole(), points, PixelNoise{NoiseDistribution::kUniform, 1.0, 3});
  for (int k = 0; k < 100; ++k)
    for (const auto& pixel : uniform.Observe().pixels) EXPECT_LE((*pixel - truth).cwiseAbs().maxCoeff(), 1.0);
}

}  // namespace
}  // namespace vsplan
