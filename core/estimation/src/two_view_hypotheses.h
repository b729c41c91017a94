#pragma once
// The linear stage of two-view estimation: seeded RANSAC fits of the three
// models on the bearings of both views, and the starts they give the joint
// refinement (pose_estimation.h, steps 2-3).
//
// Every usable hypothesis gives starts, not only the best-scoring one: on
// weak geometry (few points, a narrow target, a plane) the linear residuals
// do not rank the hypotheses the way the reprojection error does, so the
// refinement runs from each and the refined costs decide.

#include <limits>
#include <optional>
#include <vector>

#include "two_view_geometry.h"
#include "two_view_refinement.h"
#include "vsplan/core/estimation/pose_estimation.h"

namespace vsplan {

// One fitted linear model: E, H or R with its inliers at the linear threshold.
struct ModelFit {
  EstimationMethod method = EstimationMethod::kEssential;
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  // E, H or R
  std::vector<bool> inliers;
  int num_inliers = 0;
  double msac = std::numeric_limits<double>::infinity();  // sum of min(r^2, threshold^2), px^2
  // Other usable hypotheses of the same model, best first.
  std::vector<ModelFit> runners_up;
};

struct LinearFits {
  std::optional<ModelFit> essential;
  std::optional<ModelFit> homography;
  std::optional<ModelFit> rotation;
};

// The linear threshold (px, a distance in the joint image space of both
// views): loose, because the linear residuals of true correspondences on weak
// geometry reach several times the noise; the refinement's chi-square test
// revises the inliers.
double LinearThresholdPx(const MeasurementNoise& noise);

// RANSAC of each model; a fit is kept only when it explains at least
// kMinInlierShare of the correspondences with the model's minimum count.
LinearFits FitLinearModels(const std::vector<BearingPair>& pairs, double threshold_px,
                           const EstimationOptions& options);

// A start of the joint refinement: a pose and the points (initial frame,
// units of t) in the refinement model's form.
struct RefinementStart {
  TranslationModel model = TranslationModel::kUnitNorm;
  EstimationMethod source = EstimationMethod::kEssential;  // the linear model it came from
  TwoViewState state;
  std::vector<bool> inliers;  // the linear inliers, less those behind a camera
};

// Every start of every fit, distinct poses only: for the general structure
// (kUnitNorm) the decompositions of each essential hypothesis that put the
// most inliers in front of both cameras (Hartley & Zisserman §9.6.3) and,
// when the plane or the rotation explains as many correspondences as the
// essential matrix (a degenerate configuration for it), the homography's
// decompositions and the rotation with the translation that best explains
// the parallax; for the plane (kPlanar) the homography's decompositions; for
// the rotation (kZero) the rotation. Empty when no fit is usable.
std::vector<RefinementStart> RefinementStarts(const LinearFits& fits, const std::vector<BearingPair>& pairs);

// The general structure (kUnitNorm) started from each decomposition of the
// homography, judged on every correspondence in front: the fallback when no
// essential start refines to a usable minimum (a nearly planar target seen
// from afar, where the essential fits put points behind a camera and the
// refinement from them runs off to infinity). Empty without a homography.
std::vector<RefinementStart> GeneralStartsFromPlane(const LinearFits& fits, const std::vector<BearingPair>& pairs);

// Fewer than 8 correspondences: true when a plane or a rotation explains all
// of them within the linear threshold (a non-planar scene leaves tens of
// pixels of parallax).
bool PlaneOrRotationExplainsAll(const LinearFits& fits, const std::vector<BearingPair>& pairs, double threshold_px);

}  // namespace vsplan
