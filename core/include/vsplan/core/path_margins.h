#pragma once
// Constraint margins of a camera path over the whole interval w in [0, 1]
// (issue 3 §2, §4), each the exact minimum from the polynomials themselves:
// no sampling. Frames: the path is T_initial_camera(w) (camera_path.h);
// points, obstacles and half-spaces are in the initial camera frame.
//
// Every constraint is a ratio N(w) / D(w) of polynomials with D > 0 on the
// interval (for the image bounds D = c_z, the scaled depth, which must be
// certified positive first), or a polynomial. The minimum of a ratio is at an
// end or at a real root of N' D - N D' (the derivative's numerator), found by
// the certified root isolation of interval_minimum.h.

#include <Eigen/Core>
#include <limits>

#include "vsplan/core/camera.h"
#include "vsplan/core/camera_path.h"
#include "vsplan/core/polynomial.h"

namespace vsplan {

// The minimum of a constraint over w in [0, 1], in the constraint's unit.
struct PathMargin {
  double value = 0.0;  // the smallest value found, reached at w (an upper bound of the minimum)
  double w = 0.0;
  // A lower bound of the minimum; certified where the producer says so
  // (AtomMinima, CertifySampledMotion); -infinity when none is known.
  double lower_bound = -std::numeric_limits<double>::infinity();
};

// min over [0, 1] of N(w) / D(w). Precondition: D > 0 on [0, 1].
PathMargin MinimumOfRatio(const Polynomial& numerator, const Polynomial& denominator);

// Depth of point h along the optical axis, metres (Shen–Chesi (29), (33)):
// min of c_z(w) / |r(w)|^2.
PathMargin DepthMargin(const CameraPath& path, const Eigen::Vector3d& h_initial);

// Pinhole camera (xi = 0 only, checked): the smallest distance in pixels from
// the projection of h to the image border (the pixel-centre rectangle
// [0, width - 1] x [0, height - 1]), over the four sides (Chesi (27)–(30)).
// Precondition: DepthMargin(path, h).value > 0 (the projection exists).
PathMargin PinholeImageMargin(const CameraPath& path, const UnifiedCamera& camera, const Eigen::Vector3d& h_initial);

// Clearance |t(w) - center| - safe_distance, metres (Shen–Chesi (26)–(28)).
PathMargin ObstacleMargin(const CameraPath& path, const Eigen::Vector3d& center_initial, double safe_distance_m);

// n^T t(w) - offset for a unit normal n, metres (Chesi (31)).
PathMargin WorkspaceMargin(const CameraPath& path, const Eigen::Vector3d& normal_initial, double offset_m);

}  // namespace vsplan
