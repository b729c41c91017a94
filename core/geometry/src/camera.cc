#include "vsplan/core/geometry/camera.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

#include "vsplan/core/base/result.h"
#include "vsplan/core/geometry/rotation.h"

namespace vsplan {

UnifiedCamera::UnifiedCamera(const CameraIntrinsics& intrinsics) : intrinsics_(intrinsics) {
  VSPLAN_CHECK(!ValidateIntrinsics(intrinsics).has_value());
}

bool UnifiedCamera::IsProjectable(const Eigen::Vector3d& p_camera) const {
  const double rho = p_camera.norm();
  if (!(rho > 0.0)) return false;
  const double xi = intrinsics_.xi;
  return xi <= 1.0 ? p_camera.z() + xi * rho > 0.0 : xi * p_camera.z() + rho > 0.0;
}

std::optional<Eigen::Vector2d> UnifiedCamera::Project(const Eigen::Vector3d& p_camera,
                                                      Eigen::Matrix<double, 2, 3>* jacobian) const {
  if (!IsProjectable(p_camera)) return std::nullopt;
  const double rho = p_camera.norm();
  const double denominator = p_camera.z() + intrinsics_.xi * rho;
  const Eigen::Vector2d normalized = p_camera.head<2>() / denominator;
  if (jacobian != nullptr) {
    // d(x, y)/dP = (I_2x3 * D - (X, Y)^T dD/dP) / D^2 with dD/dP = e3^T + xi P^T / rho.
    const Eigen::RowVector3d d_denominator = Eigen::RowVector3d::UnitZ() + intrinsics_.xi * p_camera.transpose() / rho;
    Eigen::Matrix<double, 2, 3> d_normalized = Eigen::Matrix<double, 2, 3>::Zero();
    d_normalized(0, 0) = 1.0 / denominator;
    d_normalized(1, 1) = 1.0 / denominator;
    d_normalized -= normalized * d_denominator / denominator;
    Eigen::Matrix2d d_pixel;
    d_pixel << intrinsics_.fx, intrinsics_.skew, 0.0, intrinsics_.fy;
    *jacobian = d_pixel * d_normalized;
  }
  return NormalizedToPixel(normalized);
}

Eigen::Vector2d UnifiedCamera::PixelToNormalized(const Eigen::Vector2d& pixel) const {
  const double y = (pixel.y() - intrinsics_.cy) / intrinsics_.fy;
  const double x = (pixel.x() - intrinsics_.cx - intrinsics_.skew * y) / intrinsics_.fx;
  return {x, y};
}

Eigen::Vector2d UnifiedCamera::NormalizedToPixel(const Eigen::Vector2d& normalized) const {
  return {intrinsics_.fx * normalized.x() + intrinsics_.skew * normalized.y() + intrinsics_.cx,
          intrinsics_.fy * normalized.y() + intrinsics_.cy};
}

std::optional<Eigen::Vector3d> UnifiedCamera::BackProject(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d normalized = PixelToNormalized(pixel);
  const double r2 = normalized.squaredNorm();
  const double xi = intrinsics_.xi;
  const double discriminant = 1.0 + (1.0 - xi * xi) * r2;
  if (!(discriminant > 0.0)) return std::nullopt;
  // Point on the unit sphere: eta (x, y, 1) - (0, 0, xi), eta the positive root
  // of |eta (x, y, 1) - xi e3| = 1 (the far sheet for xi > 1, see IsProjectable).
  const double eta = (xi + std::sqrt(discriminant)) / (1.0 + r2);
  Eigen::Vector3d bearing(eta * normalized.x(), eta * normalized.y(), eta - xi);
  return bearing.normalized();  // already unit up to rounding
}

std::optional<Eigen::Vector2d> UnifiedCamera::LiftToVirtualPlane(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d normalized = PixelToNormalized(pixel);
  const double r2 = normalized.squaredNorm();
  const double xi = intrinsics_.xi;
  const double delta_squared = 1.0 + (1.0 - xi * xi) * r2;  // Shen–Chesi (6)
  const double gamma_denominator = 1.0 - xi * xi * r2;      // Shen–Chesi (5)
  if (!(delta_squared > 0.0) || !(gamma_denominator > 0.0)) return std::nullopt;
  const double gamma = (1.0 + xi * std::sqrt(delta_squared)) / gamma_denominator;
  return gamma * normalized;  // Shen–Chesi (4)
}

Eigen::Vector2d UnifiedCamera::VirtualPlaneToPixel(const Eigen::Vector2d& virtual_point) const {
  const Eigen::Vector3d ray(virtual_point.x(), virtual_point.y(), 1.0);
  const double denominator = 1.0 + intrinsics_.xi * ray.norm();
  return NormalizedToPixel(virtual_point / denominator);
}

bool UnifiedCamera::IsInImage(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() <= intrinsics_.width - 0.5 &&
         pixel.y() <= intrinsics_.height - 0.5;
}

double UnifiedCamera::PixelsPerRadian(const Eigen::Vector3d& bearing) const {
  Eigen::Matrix<double, 2, 3> jacobian;
  if (!Project(bearing, &jacobian)) return std::min(intrinsics_.fx, intrinsics_.fy);
  const Eigen::Matrix2d stretch = jacobian * TangentBasis(bearing.normalized());
  return std::sqrt(0.5 * stretch.squaredNorm());
}

namespace {
bool Finite(double value) { return std::isfinite(value); }
}  // namespace

std::optional<Error> ValidateIntrinsics(const CameraIntrinsics& c) {
  const auto invalid = [](const char* field, const char* rule) {
    return Error{ErrorCode::kInvalidCamera, std::string(field) + " must be " + rule, std::string("/") + field};
  };
  if (!Finite(c.fx) || c.fx <= 0.0) return invalid("fx", "a finite positive number of pixels");
  if (!Finite(c.fy) || c.fy <= 0.0) return invalid("fy", "a finite positive number of pixels");
  if (!Finite(c.cx)) return invalid("cx", "finite");
  if (!Finite(c.cy)) return invalid("cy", "finite");
  if (!Finite(c.skew)) return invalid("skew", "finite");
  if (!Finite(c.xi) || c.xi < 0.0) return invalid("xi", "finite and >= 0");
  if (c.width <= 0) return invalid("width", "a positive number of pixels");
  if (c.height <= 0) return invalid("height", "a positive number of pixels");
  if (!Finite(c.dead_zone_radius_px) || c.dead_zone_radius_px < 0.0)
    return invalid("dead_zone_radius_px", "finite and >= 0");
  return std::nullopt;
}

}  // namespace vsplan
