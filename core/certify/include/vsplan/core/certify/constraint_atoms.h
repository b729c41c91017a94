#pragma once
// Every constraint of a plan as a set of scalar "atoms" g(w) >= required, each
// a smooth function of w and of the path's free coefficients:
//   image      one per feature and side of the image rectangle shrunk by the
//              margin: u - margin, (width - 1 - margin) - u, likewise v (px),
//              on the corrected image trajectory of Chesi (28) for the real
//              lens (unified model included: no virtual-plane bound mapping);
//   depth      one per feature: c_z / |r|^2, the depth along the optical axis
//              (units of t; the bearing's z for a pure rotation),
//              >= min_depth (Shen–Chesi (29), (33));
//   dead_zone  one per feature when the camera has a dead zone: the distance
//              of the corrected pixel to (cx, cy), >= radius (Shen–Chesi (32));
//   obstacle   one per obstacle point: |t(w) - center| >= safe distance (m);
//   workspace  one per half-space: n^T t(w) - offset >= 0 (m).
//
// Margins compare across kinds through their normalized slack
// (value - required) / reference, with reference = half the smaller image
// side for image and dead_zone (px), the scene's depth_scale for depth, the
// safe distance for an obstacle and max(|t_initial_desired|, depth_scale)
// for workspace: a slack of 0.1 is a tenth of the relevant size whatever the
// kind.
//
// Thread-safety: pure functions; safe to call concurrently.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>
#include <vector>

#include "vsplan/core/path/camera_path.h"
#include "vsplan/core/scene/plan_constraints.h"
#include "vsplan/core/scene/planning_scene.h"

namespace vsplan {

enum class ConstraintKind { kImage, kDepth, kDeadZone, kObstacle, kWorkspace };
// The wire names, with units: "image_px", "depth_m", "dead_zone_px",
// "obstacle_m", "workspace_m".
std::string_view ConstraintKindName(ConstraintKind kind);

enum class ImageSide { kLeft, kRight, kTop, kBottom };

struct ConstraintAtom {
  ConstraintKind kind = ConstraintKind::kDepth;
  int index = 0;                      // feature, obstacle or half-space index
  ImageSide side = ImageSide::kLeft;  // image atoms only
  double required = 0.0;              // g(w) >= required, in the kind's unit
  double reference = 1.0;             // normalization unit (> 0)
  // Obstacle: its centre (m); workspace: the unit normal; initial camera frame.
  Eigen::Vector3d vector_initial = Eigen::Vector3d::Zero();
  double offset_m = 0.0;  // workspace: g = normal^T t - offset_m
};

// The atoms of the constraints on the scene, in a fixed order: per feature
// (4 image sides, depth, dead zone if any), then obstacles, then half-spaces.
// Precondition: ValidatePlanConstraints(scene, constraints) passed.
std::vector<ConstraintAtom> BuildConstraintAtoms(const PlanningScene& scene, const PlanConstraints& constraints);

// The corrected pixel of feature i at pose {R, t} and path parameter w:
// the projection plus Chesi (28)'s linear correction, which makes the image
// trajectory pass exactly through the measured pixels at w = 0 and w = 1.
// nullopt when the point is not projectable.
std::optional<Eigen::Vector2d> CorrectedPixel(const PlanningScene& scene, int feature,
                                              const Eigen::Matrix3d& R_initial_camera,
                                              const Eigen::Vector3d& t_initial_camera, double w);

// Values g(w) of every atom on the path at w, in their units. When
// `jacobian` is given it receives d g / d x (atoms x path.FreeCoefficientCount()),
// x = path.FreeCoefficients(). Returns false when some feature is not
// projectable at w (the image atoms are undefined there).
bool EvaluateAtoms(const CameraPath& path, const PlanningScene& scene, const std::vector<ConstraintAtom>& atoms,
                   double w, Eigen::VectorXd* values, Eigen::MatrixXd* jacobian = nullptr);

// The minimum of an atom over w in [0, 1], in the atom's unit.
struct AtomMinimum {
  double value = 0.0;  // the smallest value found, reached at w (an upper bound of the minimum)
  double w = 0.0;
  // A lower bound of the minimum, certified where the producer says so
  // (AtomMinima, CertifySampledMotion); -infinity when none is known.
  double lower_bound = -std::numeric_limits<double>::infinity();
};

// A certified lower bound of every atom's minimum over the continuous
// interval w in [0, 1], with the smallest value found and where
// (atom_minima.cc): lower_bound <= min_w g(w) <= value = g(w) up to rounding.
// lower_bound is a theorem about the double inputs (the path's coefficients,
// the scene, the atoms): a positivity proof in interval arithmetic, no
// sampling and no candidate search decides it. value - lower_bound is at
// most CertificateGap(atom, value) unless a proof could not decide and the
// interval branch and bound ran out of boxes. An image or dead-zone atom
// whose feature is not certainly in front of the camera on the whole path
// (depth lower bound <= 0) has lower_bound = -infinity.
//
// The method that proves the bounds: positivity proofs of the atom compared
// with a level, in Bernstein form (the default, and what certificates use),
// or interval branch and bound on the atom itself alone (its fallback, slower;
// selectable so that tests can hold one against the other).
enum class MinimumProofMethod { kBernstein, kIntervalBranchAndBound };
std::vector<AtomMinimum> AtomMinima(const CameraPath& path, const PlanningScene& scene,
                                    const std::vector<ConstraintAtom>& atoms,
                                    MinimumProofMethod method = MinimumProofMethod::kBernstein);

inline bool IsFeatureAtom(const ConstraintAtom& atom) {
  return atom.kind == ConstraintKind::kImage || atom.kind == ConstraintKind::kDepth ||
         atom.kind == ConstraintKind::kDeadZone;
}

// The gap AtomMinima aims for: a billionth of the atom's reference size
// (2.4e-7 px on a 640 x 480 image) or a millionth of its distance to the
// requirement, whichever is larger.
inline constexpr double kCertificateGapOfReference = 1e-9;
inline constexpr double kCertificateGapOfSlack = 1e-6;
inline double CertificateGap(const ConstraintAtom& atom, double value) {
  return std::max(kCertificateGapOfReference * atom.reference,
                  kCertificateGapOfSlack * std::abs(value - atom.required));
}

inline double NormalizedSlack(const ConstraintAtom& atom, double value) {
  return (value - atom.required) / atom.reference;
}

}  // namespace vsplan
