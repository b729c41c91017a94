#pragma once
// The unified (Mei / Geyer) central camera model; a pinhole is xi = 0.
//
// Axes: x right, y down, z forward (optical axis). Pixels: u right, v down;
// (0, 0) is the centre of the top-left pixel, so the image covers
// [-0.5, width - 0.5] x [-0.5, height - 0.5] and a pixel centre lies in
// [0, width - 1] x [0, height - 1].
//
// Projection of a camera-frame point P = (X, Y, Z), rho = |P| (Shen–Chesi (2), (7)):
//   x = X / (Z + xi rho),  y = Y / (Z + xi rho)            normalized coordinates
//   u = fx x + skew y + cx, v = fy y + cy                  pixels (K applied)
// Lifting to the virtual plane (Shen–Chesi (3)–(6)): the virtual point is the
// perspective projection m = (X / Z, Y / Z) of the same ray, i.e. gamma (x, y)
// with gamma = (1 + xi delta) / (1 - xi^2 r^2), delta = sqrt(1 + (1 - xi^2) r^2),
// r^2 = x^2 + y^2. It exists only for rays with Z > 0.
//
// Units: fx, fy, cx, cy, skew in pixels; xi dimensionless (>= 0); points in
// metres (any consistent unit: projection is scale invariant).

#include <Eigen/Core>
#include <optional>
#include <string>

#include "vsplan/core/base/result.h"

namespace vsplan {

struct CameraIntrinsics {
  double fx = 0.0;                   // px
  double fy = 0.0;                   // px
  double cx = 0.0;                   // px
  double cy = 0.0;                   // px
  double skew = 0.0;                 // px
  double xi = 0.0;                   // unified-model mirror parameter; 0 = pinhole
  int width = 0;                     // px
  int height = 0;                    // px
  double dead_zone_radius_px = 0.0;  // catadioptric blind disk around (cx, cy); 0 = none
};

// Pure functions of the intrinsics. Thread-safe (immutable after construction).
class UnifiedCamera {
 public:
  // Precondition: fx, fy > 0, xi >= 0, width, height > 0 (checked; validate
  // user input before, see ValidateIntrinsics).
  explicit UnifiedCamera(const CameraIntrinsics& intrinsics);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  double xi() const { return intrinsics_.xi; }

  // True when P lies on the side of the sphere that the model maps one-to-one
  // onto the image: Z / rho > -min(xi, 1 / xi). For xi <= 1 this is
  // Z + xi rho > 0; for xi > 1 it is xi Z + rho > 0 (the rays of the far
  // sheet beyond the tangent cone from the projection centre fold back).
  bool IsProjectable(const Eigen::Vector3d& p_camera) const;

  // Pixels of P, or nullopt when not projectable. When `jacobian` is given it
  // receives d(u, v) / dP (2x3, px per metre).
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_camera,
                                         Eigen::Matrix<double, 2, 3>* jacobian = nullptr) const;

  // K^-1 and K on normalized coordinates (x, y) (the model's image plane z = 1).
  Eigen::Vector2d PixelToNormalized(const Eigen::Vector2d& pixel) const;
  Eigen::Vector2d NormalizedToPixel(const Eigen::Vector2d& normalized) const;

  // The unit bearing of a pixel's ray, or nullopt outside the model's image
  // disk (r^2 >= 1 / (xi^2 - 1) for xi > 1).
  std::optional<Eigen::Vector3d> BackProject(const Eigen::Vector2d& pixel) const;

  // Virtual-plane point m = (X / Z, Y / Z) of a pixel (Shen–Chesi (3)–(6)), or
  // nullopt when the ray has Z <= 0 (fisheye beyond 90 degrees).
  std::optional<Eigen::Vector2d> LiftToVirtualPlane(const Eigen::Vector2d& pixel) const;
  // The pixel of the ray through virtual point (m, 1); inverse of the lift.
  Eigen::Vector2d VirtualPlaneToPixel(const Eigen::Vector2d& virtual_point) const;

  // Pixel centre inside the image: u in [-0.5, width - 0.5], v likewise.
  bool IsInImage(const Eigen::Vector2d& pixel) const;

  // Local scale of the projection at a bearing: the root-mean-square of the
  // two singular values of d(pixel)/d(angle), px per radian. Used to express
  // angular residuals in pixels (RANSAC thresholds, model selection).
  double PixelsPerRadian(const Eigen::Vector3d& bearing) const;

 private:
  CameraIntrinsics intrinsics_;
};

// Empty when the intrinsics describe a camera; otherwise invalid_camera with
// the field at fault relative to the camera object ("/fx", "/xi", ...) and a
// message naming it.
std::optional<Error> ValidateIntrinsics(const CameraIntrinsics& intrinsics);

}  // namespace vsplan
