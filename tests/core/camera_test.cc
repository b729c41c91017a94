// UnifiedCamera against OpenCV's omnidir module (the external reference for
// the Mei model), against numerical derivatives and against its own inverses.

#include "vsplan/core/geometry/camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace vsplan {
namespace {

// Pinhole, fisheye, parabolic (xi = 1), and two xi > 1 (1.291 is the value of
// the Shen–Chesi fisheye experiments).
const std::vector<double> kXiValues = {0.0, 0.3, 0.8, 1.0, 1.291, 1.5};

// OpenCV normalizes P to the sphere before dividing by Z/rho + xi; the two
// operation orders differ by a few ulps times the conditioning of the division,
// ~1e-15 relative away from the edge of the projectable region.
constexpr double kOpenCvRelativeTolerance = 1e-9;
// Points closer than this to the edge of the projectable region (in
// (Z + xi rho) / rho, resp. (xi Z + rho) / rho) are ill-conditioned: the
// pixel grows as 1 / margin and rounding with it.
constexpr double kMinProjectableMargin = 1e-3;
// OpenCV's undistortPoints solves for Zs with (-b + sqrt(...)) / 2a, which
// cancels as Z -> 0: compare on rays with Z / rho >= 0.1 (< 84 degrees).
constexpr double kMinLiftCosine = 0.1;
// Central differences with h = 1e-6 |P|: truncation O(h^2) ~ 1e-12 relative,
// rounding eps |u| / h ~ 1e-9 relative at worst.
constexpr double kJacobianStepRelative = 1e-6;
constexpr double kJacobianRelativeTolerance = 1e-6;
// Closed-form round trips: a few ulps, amplified at most ~100 x near the
// 5 % margin kept from the projectable edge.
constexpr double kRoundTripTolerance = 1e-12;
constexpr double kRoundTripMargin = 0.05;
constexpr int kPointsPerXi = 2000;

CameraIntrinsics TestIntrinsics(double xi) {
  CameraIntrinsics c;
  c.fx = 420.0;
  c.fy = 405.0;
  c.cx = 331.5;
  c.cy = 236.25;
  c.skew = 1.75;  // exercised on purpose: OpenCV's K carries it in K(0, 1)
  c.xi = xi;
  c.width = 640;
  c.height = 480;
  return c;
}

// Margin of P from the edge of the projectable region, as a fraction of rho
// (Z / rho + min(xi, 1 / xi) for xi > 0, Z / rho for xi = 0).
double ProjectableMargin(const Eigen::Vector3d& p, double xi) {
  const double cosine = p.z() / p.norm();
  const double limit = xi == 0.0 ? 0.0 : std::min(xi, 1.0 / xi);
  return cosine + limit;
}

// Directions uniform on the sphere (all angles from the axis, beyond 90
// degrees included), distances log-uniform in [0.05, 20] m.
std::vector<Eigen::Vector3d> RandomPoints(std::uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> azimuth(0.0, 2.0 * std::numbers::pi);
  std::uniform_real_distribution<double> log_distance(std::log(0.05), std::log(20.0));
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    const double z = unit(rng);
    const double a = azimuth(rng);
    const double r = std::sqrt(1.0 - z * z);
    points.push_back(std::exp(log_distance(rng)) * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z));
  }
  return points;
}

// Projectable points with at least `margin` from the edge.
std::vector<Eigen::Vector3d> ProjectablePoints(std::uint64_t seed, double xi, double margin, int count) {
  std::vector<Eigen::Vector3d> points;
  std::uint64_t round = 0;
  while (static_cast<int>(points.size()) < count) {
    for (const Eigen::Vector3d& p : RandomPoints(seed + 1000003 * round++, count)) {
      if (ProjectableMargin(p, xi) > margin && static_cast<int>(points.size()) < count) points.push_back(p);
    }
  }
  return points;
}

double RelativeError(const Eigen::VectorXd& actual, const Eigen::VectorXd& expected) {
  return (actual - expected).norm() / std::max(1.0, expected.norm());
}

cv::Matx33d OpenCvK(const CameraIntrinsics& c) {
  return cv::Matx33d(c.fx, c.skew, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0);
}

std::vector<Eigen::Vector2d> OpenCvProject(const std::vector<Eigen::Vector3d>& points, const CameraIntrinsics& c) {
  cv::Mat object(1, static_cast<int>(points.size()), CV_64FC3);
  for (std::size_t i = 0; i < points.size(); ++i)
    object.at<cv::Vec3d>(0, static_cast<int>(i)) = cv::Vec3d(points[i].x(), points[i].y(), points[i].z());
  cv::Mat image;
  cv::omnidir::projectPoints(object, image, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), OpenCvK(c), c.xi,
                             cv::Vec4d(0, 0, 0, 0));
  std::vector<Eigen::Vector2d> pixels;
  for (int i = 0; i < image.cols * image.rows; ++i) {
    const cv::Vec2d p = image.at<cv::Vec2d>(i);
    pixels.emplace_back(p[0], p[1]);
  }
  return pixels;
}

std::vector<Eigen::Vector2d> OpenCvUndistort(const std::vector<Eigen::Vector2d>& pixels, const CameraIntrinsics& c) {
  cv::Mat distorted(1, static_cast<int>(pixels.size()), CV_64FC2);
  for (std::size_t i = 0; i < pixels.size(); ++i)
    distorted.at<cv::Vec2d>(0, static_cast<int>(i)) = cv::Vec2d(pixels[i].x(), pixels[i].y());
  cv::Mat undistorted;
  cv::omnidir::undistortPoints(distorted, undistorted, OpenCvK(c), cv::Vec4d(0, 0, 0, 0),
                               cv::Mat(1, 1, CV_64F, cv::Scalar(c.xi)), cv::Matx33d::eye());
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < undistorted.cols * undistorted.rows; ++i) {
    const cv::Vec2d p = undistorted.at<cv::Vec2d>(i);
    points.emplace_back(p[0], p[1]);
  }
  return points;
}

TEST(UnifiedCameraTest, ProjectAgreesWithOpenCvOmnidir) {
  for (const double xi : kXiValues) {
    SCOPED_TRACE("xi = " + std::to_string(xi));
    const CameraIntrinsics intrinsics = TestIntrinsics(xi);
    const UnifiedCamera camera(intrinsics);
    const std::vector<Eigen::Vector3d> points = ProjectablePoints(7, xi, kMinProjectableMargin, kPointsPerXi);
    const std::vector<Eigen::Vector2d> expected = OpenCvProject(points, intrinsics);
    ASSERT_EQ(expected.size(), points.size());
    int beyond_90_degrees = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::optional<Eigen::Vector2d> pixel = camera.Project(points[i]);
      ASSERT_TRUE(pixel.has_value()) << points[i].transpose();
      EXPECT_LE(RelativeError(*pixel, expected[i]), kOpenCvRelativeTolerance)
          << "P = " << points[i].transpose() << " ours " << pixel->transpose() << " OpenCV " << expected[i].transpose();
      if (points[i].z() < 0.0) ++beyond_90_degrees;
    }
    // Every xi > 0 sees beyond 90 degrees: the sample must have covered it.
    if (xi > 0.0) {
      EXPECT_GT(beyond_90_degrees, 50);
    }
  }
}

TEST(UnifiedCameraTest, IsProjectableMatchesGeometricDefinition) {
  // Z / rho > -min(xi, 1 / xi); xi = 0: Z > 0. For xi <= 1 that is
  // Z + xi rho > 0, for xi > 1 it is xi Z + rho > 0.
  for (const double xi : kXiValues) {
    SCOPED_TRACE("xi = " + std::to_string(xi));
    const UnifiedCamera camera(TestIntrinsics(xi));
    int projectable = 0;
    int not_projectable = 0;
    for (const Eigen::Vector3d& p : RandomPoints(11, 5000)) {
      const double rho = p.norm();
      const bool expected = xi <= 1.0 ? p.z() + xi * rho > 0.0 : xi * p.z() + rho > 0.0;
      EXPECT_EQ(camera.IsProjectable(p), expected) << p.transpose();
      EXPECT_EQ(camera.Project(p).has_value(), expected) << p.transpose();
      (expected ? projectable : not_projectable)++;
    }
    EXPECT_GT(projectable, 0);
    if (xi != 1.0) {  // xi = 1 loses only the back pole, which random points miss
      EXPECT_GT(not_projectable, 0);
    }
  }
}

TEST(UnifiedCameraTest, LiftToVirtualPlaneAgreesWithOpenCvUndistortPoints) {
  for (const double xi : kXiValues) {
    SCOPED_TRACE("xi = " + std::to_string(xi));
    const CameraIntrinsics intrinsics = TestIntrinsics(xi);
    const UnifiedCamera camera(intrinsics);
    std::vector<Eigen::Vector3d> points;
    for (const Eigen::Vector3d& p : ProjectablePoints(13, xi, kMinProjectableMargin, 4 * kPointsPerXi))
      if (p.z() >= kMinLiftCosine * p.norm()) points.push_back(p);
    ASSERT_GE(points.size(), 1000u);
    std::vector<Eigen::Vector2d> pixels;
    for (const Eigen::Vector3d& p : points) pixels.push_back(*camera.Project(p));
    const std::vector<Eigen::Vector2d> expected = OpenCvUndistort(pixels, intrinsics);
    ASSERT_EQ(expected.size(), pixels.size());
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      const std::optional<Eigen::Vector2d> lifted = camera.LiftToVirtualPlane(pixels[i]);
      ASSERT_TRUE(lifted.has_value()) << points[i].transpose();
      EXPECT_LE(RelativeError(*lifted, expected[i]), kOpenCvRelativeTolerance) << "pixel " << pixels[i].transpose();
      // OpenCV's output is the perspective projection of the ray.
      const Eigen::Vector2d perspective = points[i].head<2>() / points[i].z();
      EXPECT_LE(RelativeError(expected[i], perspective), kOpenCvRelativeTolerance) << "P = " << points[i].transpose();
    }
  }
}

TEST(UnifiedCameraTest, ProjectJacobianMatchesCentralDifferences) {
  constexpr double kMinJacobianMargin = 0.05;  // derivatives grow as 1 / margin^2 at the edge
  for (const double xi : kXiValues) {
    SCOPED_TRACE("xi = " + std::to_string(xi));
    const UnifiedCamera camera(TestIntrinsics(xi));
    for (const Eigen::Vector3d& p : ProjectablePoints(17, xi, kMinJacobianMargin, 1000)) {
      Eigen::Matrix<double, 2, 3> analytic;
      ASSERT_TRUE(camera.Project(p, &analytic).has_value());
      Eigen::Matrix<double, 2, 3> numeric;
      const double h = kJacobianStepRelative * p.norm();
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(k);
        numeric.col(k) = (*camera.Project(p + step) - *camera.Project(p - step)) / (2.0 * h);
      }
      EXPECT_LE((analytic - numeric).cwiseAbs().maxCoeff(), kJacobianRelativeTolerance * analytic.cwiseAbs().maxCoeff())
          << "P = " << p.transpose() << "\nanalytic\n"
          << analytic << "\nnumeric\n"
          << numeric;
    }
  }
}

TEST(UnifiedCameraTest, BackProjectInvertsProject) {
  for (const double xi : kXiValues) {
    SCOPED_TRACE("xi = " + std::to_string(xi));
    const UnifiedCamera camera(TestIntrinsics(xi));
    for (const Eigen::Vector3d& p : ProjectablePoints(19, xi, kRoundTripMargin, kPointsPerXi)) {
      const std::optional<Eigen::Vector3d> bearing = camera.BackProject(*camera.Project(p));
      ASSERT_TRUE(bearing.has_value()) << p.transpose();
      EXPECT_LE((*bearing - p.normalized()).norm(), kRoundTripTolerance) << p.transpose();
    }
  }
}

TEST(UnifiedCameraTest, ProjectInvertsBackProjectOnImagePixels) {
  for (const double xi : kXiValues) {
    SCOPED_TRACE("xi = " + std::to_string(xi));
    const CameraIntrinsics intrinsics = TestIntrinsics(xi);
    const UnifiedCamera camera(intrinsics);
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> u(-0.5, intrinsics.width - 0.5);
    std::uniform_real_distribution<double> v(-0.5, intrinsics.height - 0.5);
    int in_disk_count = 0;
    for (int i = 0; i < kPointsPerXi; ++i) {
      const double pu = u(rng);
      const Eigen::Vector2d pixel(pu, v(rng));
      const std::optional<Eigen::Vector3d> bearing = camera.BackProject(pixel);
      // For xi > 1 the image corners lie outside the image disk r^2 < 1 / (xi^2 - 1).
      const double r2 = camera.PixelToNormalized(pixel).squaredNorm();
      const bool in_disk = xi <= 1.0 || r2 * (xi * xi - 1.0) < 1.0;
      ASSERT_EQ(bearing.has_value(), in_disk) << pixel.transpose();
      if (!in_disk) continue;
      ++in_disk_count;
      EXPECT_NEAR(bearing->norm(), 1.0, kRoundTripTolerance);
      const std::optional<Eigen::Vector2d> reprojected = camera.Project(*bearing);
      ASSERT_TRUE(reprojected.has_value());
      EXPECT_LE(RelativeError(*reprojected, pixel), kRoundTripTolerance) << pixel.transpose();
    }
    EXPECT_GT(in_disk_count, kPointsPerXi / 2);
  }
}

TEST(UnifiedCameraTest, VirtualPlaneToPixelInvertsLift) {
  for (const double xi : kXiValues) {
    SCOPED_TRACE("xi = " + std::to_string(xi));
    const UnifiedCamera camera(TestIntrinsics(xi));
    for (const Eigen::Vector3d& p : ProjectablePoints(29, xi, kRoundTripMargin, kPointsPerXi)) {
      if (p.z() < kMinLiftCosine * p.norm()) continue;
      const Eigen::Vector2d pixel = *camera.Project(p);
      const std::optional<Eigen::Vector2d> lifted = camera.LiftToVirtualPlane(pixel);
      ASSERT_TRUE(lifted.has_value()) << p.transpose();
      EXPECT_LE(RelativeError(camera.VirtualPlaneToPixel(*lifted), pixel), kRoundTripTolerance);
    }
  }
}

TEST(UnifiedCameraTest, NormalizedPixelRoundTripWithSkew) {
  const UnifiedCamera camera(TestIntrinsics(0.8));
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> coordinate(-3.0, 3.0);
  for (int i = 0; i < 1000; ++i) {
    const double x = coordinate(rng);
    const Eigen::Vector2d normalized(x, coordinate(rng));
    const Eigen::Vector2d pixel = camera.NormalizedToPixel(normalized);
    // The skew enters u: u = fx x + skew y + cx (camera.h).
    EXPECT_NEAR(pixel.x(), 420.0 * normalized.x() + 1.75 * normalized.y() + 331.5,
                kRoundTripTolerance * std::abs(pixel.x()));
    EXPECT_NEAR(pixel.y(), 405.0 * normalized.y() + 236.25, kRoundTripTolerance * std::abs(pixel.y()));
    EXPECT_LE(RelativeError(camera.PixelToNormalized(pixel), normalized), kRoundTripTolerance);
    EXPECT_LE(RelativeError(camera.NormalizedToPixel(camera.PixelToNormalized(pixel)), pixel), kRoundTripTolerance);
  }
}

TEST(UnifiedCameraTest, LiftOfProjectIsThePerspectiveProjection) {
  for (const double xi : kXiValues) {
    SCOPED_TRACE("xi = " + std::to_string(xi));
    const UnifiedCamera camera(TestIntrinsics(xi));
    int compared = 0;
    for (const Eigen::Vector3d& p : ProjectablePoints(37, xi, kRoundTripMargin, kPointsPerXi)) {
      if (p.z() < kMinLiftCosine * p.norm()) continue;
      const std::optional<Eigen::Vector2d> lifted = camera.LiftToVirtualPlane(*camera.Project(p));
      ASSERT_TRUE(lifted.has_value()) << p.transpose();
      const Eigen::Vector2d perspective = p.head<2>() / p.z();
      EXPECT_LE(RelativeError(*lifted, perspective), kRoundTripTolerance) << p.transpose();
      ++compared;
    }
    EXPECT_GT(compared, 500);
  }
}

TEST(UnifiedCameraTest, PinholeLiftIsIdentityOnNormalizedCoordinates) {
  // gamma = (1 + 0 delta) / (1 - 0) = 1 exactly: no rounding at all.
  constexpr double kExact = 0.0;
  const UnifiedCamera camera(TestIntrinsics(0.0));
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> coordinate(-1000.0, 1000.0);
  for (int i = 0; i < 1000; ++i) {
    const double u = coordinate(rng);
    const Eigen::Vector2d pixel(u, coordinate(rng));
    const std::optional<Eigen::Vector2d> lifted = camera.LiftToVirtualPlane(pixel);
    ASSERT_TRUE(lifted.has_value());
    EXPECT_LE((*lifted - camera.PixelToNormalized(pixel)).norm(), kExact);
    EXPECT_LE((camera.VirtualPlaneToPixel(*lifted) - pixel).norm(), kRoundTripTolerance * pixel.norm());
  }
}

Eigen::Vector3d DirectionAtAngleDeg(double degrees) {
  const double angle = degrees * std::numbers::pi / 180.0;
  return {std::sin(angle) * std::cos(0.3), std::sin(angle) * std::sin(0.3), std::cos(angle)};
}

TEST(UnifiedCameraTest, IsProjectableEdgeCases) {
  for (const double xi : kXiValues) {
    EXPECT_FALSE(UnifiedCamera(TestIntrinsics(xi)).IsProjectable(Eigen::Vector3d::Zero())) << xi;
    EXPECT_FALSE(UnifiedCamera(TestIntrinsics(xi)).Project(Eigen::Vector3d::Zero()).has_value()) << xi;
  }

  const UnifiedCamera pinhole(TestIntrinsics(0.0));
  EXPECT_FALSE(pinhole.IsProjectable(Eigen::Vector3d(0.3, -0.2, 0.0)));
  EXPECT_FALSE(pinhole.IsProjectable(Eigen::Vector3d(0.3, -0.2, -1e-12)));
  EXPECT_FALSE(pinhole.IsProjectable(Eigen::Vector3d(0.0, 0.0, -1.0)));
  EXPECT_TRUE(pinhole.IsProjectable(Eigen::Vector3d(0.3, -0.2, 1e-12)));

  // xi = 1.5: the projectable cap is Z / rho > -1 / 1.5 (up to 131.8 degrees).
  const UnifiedCamera fisheye(TestIntrinsics(1.5));
  const Eigen::Vector3d at_100_degrees = 2.0 * DirectionAtAngleDeg(100.0);
  ASSERT_GT(1.5 * at_100_degrees.z() + at_100_degrees.norm(), 0.0);
  EXPECT_TRUE(fisheye.IsProjectable(at_100_degrees));
  EXPECT_TRUE(fisheye.Project(at_100_degrees).has_value());
  // Beyond the tangent cone: the folded sheet (xi Z + rho <= 0), although
  // Z + xi rho > 0 there, i.e. the bare formula would give a pixel.
  const Eigen::Vector3d at_140_degrees = 2.0 * DirectionAtAngleDeg(140.0);
  ASSERT_LE(1.5 * at_140_degrees.z() + at_140_degrees.norm(), 0.0);
  ASSERT_GT(at_140_degrees.z() + 1.5 * at_140_degrees.norm(), 0.0);
  EXPECT_FALSE(fisheye.IsProjectable(at_140_degrees));
  EXPECT_FALSE(fisheye.Project(at_140_degrees).has_value());
}

TEST(UnifiedCameraTest, BackProjectOutsideImageDiskIsEmpty) {
  // xi = 1.5: the image disk is r^2 < 1 / (xi^2 - 1) = 0.8.
  const UnifiedCamera fisheye(TestIntrinsics(1.5));
  const double disk_radius = std::sqrt(1.0 / (1.5 * 1.5 - 1.0));
  const Eigen::Vector2d direction = Eigen::Vector2d(0.6, -0.8);
  EXPECT_TRUE(fisheye.BackProject(fisheye.NormalizedToPixel(0.999 * disk_radius * direction)).has_value());
  EXPECT_FALSE(fisheye.BackProject(fisheye.NormalizedToPixel(1.001 * disk_radius * direction)).has_value());
  EXPECT_FALSE(fisheye.BackProject(fisheye.NormalizedToPixel(3.0 * direction)).has_value());
  EXPECT_FALSE(fisheye.LiftToVirtualPlane(fisheye.NormalizedToPixel(3.0 * direction)).has_value());
}

TEST(UnifiedCameraTest, LiftBeyond90DegreesIsEmpty) {
  for (const double xi : {0.8, 1.0, 1.5}) {
    SCOPED_TRACE("xi = " + std::to_string(xi));
    const UnifiedCamera camera(TestIntrinsics(xi));
    const Eigen::Vector3d ray = DirectionAtAngleDeg(100.0);
    const std::optional<Eigen::Vector2d> pixel = camera.Project(ray);
    ASSERT_TRUE(pixel.has_value());
    EXPECT_FALSE(camera.LiftToVirtualPlane(*pixel).has_value());
    // The ray itself is still recovered: only the virtual plane misses it.
    const std::optional<Eigen::Vector3d> bearing = camera.BackProject(*pixel);
    ASSERT_TRUE(bearing.has_value());
    EXPECT_LE((*bearing - ray).norm(), kRoundTripTolerance);
    // Just in front of 90 degrees the lift exists.
    EXPECT_TRUE(camera.LiftToVirtualPlane(*camera.Project(DirectionAtAngleDeg(80.0))).has_value());
  }
}

TEST(UnifiedCameraTest, IsInImageCoversPixelCentresPlusHalfAPixel) {
  // Pixel (0, 0) is the centre of the top-left pixel: the image covers
  // [-0.5, width - 0.5] x [-0.5, height - 0.5], edges included.
  constexpr double kJustOutside = 1e-9;
  const UnifiedCamera camera(TestIntrinsics(0.3));
  EXPECT_TRUE(camera.IsInImage({-0.5, -0.5}));
  EXPECT_TRUE(camera.IsInImage({639.5, 479.5}));
  EXPECT_TRUE(camera.IsInImage({320.0, 240.0}));
  EXPECT_FALSE(camera.IsInImage({-0.5 - kJustOutside, 240.0}));
  EXPECT_FALSE(camera.IsInImage({320.0, -0.5 - kJustOutside}));
  EXPECT_FALSE(camera.IsInImage({639.5 + kJustOutside, 240.0}));
  EXPECT_FALSE(camera.IsInImage({320.0, 479.5 + kJustOutside}));
  EXPECT_FALSE(camera.IsInImage({std::numeric_limits<double>::quiet_NaN(), 240.0}));
}

TEST(ValidateIntrinsicsTest, NamesTheInvalidField) {
  EXPECT_FALSE(ValidateIntrinsics(TestIntrinsics(1.0)).has_value());

  const auto expect_names = [](const CameraIntrinsics& c, const std::string& field) {
    const std::optional<Error> error = ValidateIntrinsics(c);
    ASSERT_TRUE(error.has_value()) << field;
    EXPECT_EQ(error->code, ErrorCode::kInvalidCamera);
    EXPECT_EQ(error->field, "/" + field);
    EXPECT_EQ(error->message.rfind(field + " ", 0), 0u) << "message: " << error->message;
  };
  CameraIntrinsics c = TestIntrinsics(0.5);
  c.fx = 0.0;
  expect_names(c, "fx");
  c.fx = -400.0;
  expect_names(c, "fx");
  c = TestIntrinsics(0.5);
  c.cy = std::numeric_limits<double>::quiet_NaN();
  expect_names(c, "cy");
  c = TestIntrinsics(0.5);
  c.xi = -0.1;
  expect_names(c, "xi");
  c = TestIntrinsics(0.5);
  c.width = 0;
  expect_names(c, "width");
}

TEST(UnifiedCameraTest, PixelsPerRadianAtPrincipalPoint) {
  // d(normalized radius)/d(theta) at theta = 0 is 1 / (1 + xi) in every
  // direction, so both singular values are f / (1 + xi).
  constexpr double kTolerance = 1e-12;
  for (const double xi : kXiValues) {
    CameraIntrinsics c = TestIntrinsics(xi);
    c.fx = c.fy = 500.0;
    c.skew = 0.0;
    const UnifiedCamera camera(c);
    EXPECT_NEAR(camera.PixelsPerRadian(Eigen::Vector3d::UnitZ()), 500.0 / (1.0 + xi), kTolerance * 500.0)
        << "xi = " << xi;
  }
}

TEST(UnifiedCameraTest, PixelsPerRadianOffAxisClosedForm) {
  // For a ray at theta from the axis the normalized radius is
  // r = sin(theta) / (cos(theta) + xi): radial stretch dr/dtheta =
  // (1 + xi cos) / (cos + xi)^2, tangential stretch r / sin = 1 / (cos + xi).
  constexpr double kTolerance = 1e-12;
  for (const double xi : kXiValues) {
    CameraIntrinsics c = TestIntrinsics(xi);
    c.fx = c.fy = 500.0;
    c.skew = 0.0;
    const UnifiedCamera camera(c);
    for (const double degrees : {10.0, 45.0, 80.0}) {
      const double cosine = std::cos(degrees * std::numbers::pi / 180.0);
      const double radial = (1.0 + xi * cosine) / ((cosine + xi) * (cosine + xi));
      const double tangential = 1.0 / (cosine + xi);
      const double expected = 500.0 * std::sqrt(0.5 * (radial * radial + tangential * tangential));
      EXPECT_NEAR(camera.PixelsPerRadian(DirectionAtAngleDeg(degrees)), expected, kTolerance * expected)
          << "xi = " << xi << ", theta = " << degrees;
    }
  }
}

}  // namespace
}  // namespace vsplan
