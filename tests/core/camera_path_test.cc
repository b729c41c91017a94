// The polynomial camera path against closed forms and numerical derivatives.

#include "vsplan/core/path/camera_path.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "vsplan/core/geometry/rotation.h"

namespace vsplan {
namespace {

// Boundary conditions are sums of a few coefficients: exact up to rounding.
constexpr double kBoundaryTolerance = 1e-14;
// Central differences with step 1e-6: truncation ~1e-12, rounding ~1e-10.
constexpr double kDerivativeTolerance = 1e-7;

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng, double max_angle) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> angle(0.0, max_angle);
  return ExpSO3(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized() * angle(rng));
}

CameraPath RandomPath(std::mt19937_64& rng, int sigma, int tau) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::Vector4d> free_rotation;
  std::vector<Eigen::Vector3d> free_translation;
  for (int i = 1; i < sigma; ++i) free_rotation.emplace_back(u(rng), u(rng), u(rng), u(rng));
  for (int i = 1; i < tau; ++i) free_translation.emplace_back(u(rng), u(rng), u(rng));
  return CameraPath(RandomRotation(rng, 3.0), Eigen::Vector3d(u(rng), u(rng), u(rng)), sigma, tau, free_rotation,
                    free_translation);
}

TEST(EulerParameters, EulerMatrixIsTheScaledQuaternionRotation) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector4d r(normal(rng), normal(rng), normal(rng), normal(rng));
    const Eigen::Quaterniond q(r(3), r(0), r(1), r(2));  // Eigen's constructor takes w first
    EXPECT_LT((EulerMatrix(r) / r.squaredNorm() - q.normalized().toRotationMatrix()).norm(), 1e-14);
  }
}

TEST(EulerParameters, XiOfRIsAPreimageWithNonNegativeScalarPart) {
  std::mt19937_64 rng(2);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Matrix3d R = RandomRotation(rng, M_PI);
    const Eigen::Vector4d r = EulerParametersOf(R);
    EXPECT_GE(r(3), 0.0);
    EXPECT_NEAR(r.norm(), 1.0, 1e-15);
    EXPECT_LT((EulerMatrix(r) - R).norm(), 1e-14);
  }
}

TEST(CameraPath, BoundaryConditionsHoldExactlyForEveryDegree) {
  std::mt19937_64 rng(3);
  for (int sigma = 1; sigma <= 4; ++sigma) {
    for (int tau = 1; tau <= 4; ++tau) {
      const Eigen::Matrix3d R_end = RandomRotation(rng, 3.0);
      const Eigen::Vector3d t_end(0.3, -0.2, 0.5);
      std::vector<Eigen::Vector4d> free_rotation(sigma - 1, Eigen::Vector4d(0.1, -0.2, 0.3, 0.05));
      std::vector<Eigen::Vector3d> free_translation(tau - 1, Eigen::Vector3d(-0.4, 0.2, 0.1));
      const CameraPath path(R_end, t_end, sigma, tau, free_rotation, free_translation);
      EXPECT_LT((path.R_initial_camera(0.0) - Eigen::Matrix3d::Identity()).norm(), kBoundaryTolerance);
      EXPECT_EQ(path.t_initial_camera(0.0), Eigen::Vector3d::Zero());
      EXPECT_LT((path.R_initial_camera(1.0) - R_end).norm(), kBoundaryTolerance) << sigma << " " << tau;
      EXPECT_LT((path.t_initial_camera(1.0) - t_end).norm(), kBoundaryTolerance) << sigma << " " << tau;
      for (double w : {0.1, 0.37, 0.8}) {
        const Eigen::Matrix3d R = path.R_initial_camera(w);
        EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
        EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
      }
    }
  }
}

TEST(CameraPath, StraightLineRotatesAboutTheFixedAxisByTheShorterAngle) {
  // r(w) = (1 - w) (0, 0, 0, 1) + w (sin(theta/2) u, cos(theta/2)): the axis
  // stays u and the angle is 2 atan2(w sin(theta/2), 1 - w + w cos(theta/2)).
  const Eigen::Vector3d u = Eigen::Vector3d(0.2, -0.5, 0.8).normalized();
  for (const double theta : {0.3, 2.0, 170.0 * M_PI / 180.0}) {
    const CameraPath path(ExpSO3(theta * u), Eigen::Vector3d::Zero(), 1, 1);
    for (double w = 0.0; w <= 1.0; w += 0.125) {
      const double angle = 2.0 * std::atan2(w * std::sin(theta / 2), 1.0 - w + w * std::cos(theta / 2));
      EXPECT_LT((path.R_initial_camera(w) - ExpSO3(angle * u)).norm(), 1e-14) << theta << " " << w;
    }
  }
  // The other way round 170 degrees would be 190 degrees: the path takes 170.
  const CameraPath conundrum(ExpSO3(Eigen::Vector3d(0, 0, -170.0 * M_PI / 180.0)), Eigen::Vector3d::Zero(), 1, 1);
  double previous = 0.0;
  for (double w = 0.05; w <= 1.0; w += 0.05) {
    const double angle = LogSO3(conundrum.R_initial_camera(w)).norm();
    EXPECT_GT(angle, previous);
    EXPECT_LE(angle, 170.0 * M_PI / 180.0 + 1e-12);
    previous = angle;
  }
}

TEST(CameraPath, DerivativesMatchCentralDifferences) {
  std::mt19937_64 rng(4);
  const double h = 1e-6;
  for (int k = 0; k < 20; ++k) {
    const CameraPath path = RandomPath(rng, 1 + k % 4, 1 + (k / 4) % 4);
    for (double w : {0.0, 0.3, 0.75, 1.0}) {
      const Eigen::Matrix3d dR = (path.R_initial_camera(w + h) - path.R_initial_camera(w - h)) / (2 * h);
      EXPECT_LT((dR - path.RotationDerivative(w)).norm(), kDerivativeTolerance * (1 + dR.norm()));
      const Eigen::Vector3d dt = (path.t_initial_camera(w + h) - path.t_initial_camera(w - h)) / (2 * h);
      EXPECT_LT((dt - path.TranslationDerivative(w)).norm(), kDerivativeTolerance * (1 + dt.norm()));
      const Eigen::Vector3d omega =
          LogSO3(path.R_initial_camera(w - h).transpose() * path.R_initial_camera(w + h)) / (2 * h);
      EXPECT_LT((omega - path.AngularRateCamera(w)).norm(), kDerivativeTolerance * (1 + omega.norm()));
    }
  }
}

TEST(CameraPath, ScaledPointIsTheCameraFramePointTimesTheNormSquared) {
  std::mt19937_64 rng(5);
  const Eigen::Vector3d h(0.1, -0.2, 0.9);
  for (int k = 0; k < 10; ++k) {
    const CameraPath path = RandomPath(rng, 2, 3);
    for (double w : {0.0, 0.5, 1.0}) {
      const Eigen::Vector3d expected =
          path.EulerParameters(w).squaredNorm() * path.R_initial_camera(w).transpose() * (h - path.t_initial_camera(w));
      EXPECT_LT((path.ScaledPointInCamera(h, w) - expected).norm(), 1e-13);
    }
  }
}

TEST(CameraPath, PolynomialsEvaluateToThePathAndHaveTheStatedDegrees) {
  std::mt19937_64 rng(6);
  const Eigen::Vector3d h(-0.1, 0.25, 0.8);
  for (int sigma = 1; sigma <= 3; ++sigma) {
    for (int tau = 1; tau <= 3; ++tau) {
      const CameraPath path = RandomPath(rng, sigma, tau);
      const auto r = path.EulerParameterPolynomials();
      const auto t = path.TranslationPolynomials();
      const auto c = path.ScaledPointPolynomials(h);
      EXPECT_LE(c[0].Degree(), 2 * sigma + tau);
      for (double w : {0.0, 0.2, 0.65, 1.0}) {
        const Eigen::Vector3d c_w = path.ScaledPointInCamera(h, w);
        for (int k = 0; k < 3; ++k) {
          EXPECT_NEAR(c[k].Evaluate(w), c_w(k), 1e-13) << sigma << tau << " " << w;
          EXPECT_NEAR(t[k].Evaluate(w), path.t_initial_camera(w)(k), 1e-15);
        }
        for (int k = 0; k < 4; ++k) EXPECT_NEAR(r[k].Evaluate(w), path.EulerParameters(w)(k), 1e-15);
      }
    }
  }
}

}  // namespace
}  // namespace vsplan
