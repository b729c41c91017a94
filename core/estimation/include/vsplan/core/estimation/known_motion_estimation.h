#pragma once
// Estimation with views of known motion: the start view, the desired view,
// and one or more views the robot took at poses its kinematics report. Two
// views of a plane leave two hypotheses (pose_estimation.h); a third view,
// related to the start by a known metric motion, separates them and fixes
// the metric scale (docs/closed_loop.md, probing), and the views of an
// execution keep refining the estimate (replanning).
//
// Frames (docs/conventions.md): `start` is the camera of the request's
// initial view, the `initial` frame of the two-view estimate, so a
// hypothesis' R_initial_desired is R_start_desired; a view's pose is
// T_start_view (p_start = R_start_view p_view + t_start_view).
//
// Method:
//   1. validate; a known motion without baseline (every known view's
//      translation within kMinBaselineSigmas of its kinematic sigma: a pure
//      rotation) or no known view measuring kMinKnownViewFeatures
//      correspondences is degenerate: it fixes no scale and cannot separate
//      planar hypotheses, so the hypotheses are returned as given, not
//      separated, with the reason;
//   2. the starts: each hypothesis' structure scaled so that the known
//      motion is consistent (the median, over the known views'
//      observations, of the depth of a point's start ray triangulated with
//      its ray in the known view, midpoint, Hartley & Sturm 1997 §5.3, over
//      its depth under the hypothesis; a known camera distance sets the
//      scale instead), and one start from the known motion alone: the points
//      triangulated from the start and the known view of widest baseline,
//      the desired view located on them by PnP (the target-model path of
//      pose_estimation.h). Weak two-view geometry can leave every hypothesis
//      far from the truth, and the known view can leave a minimum no
//      two-view hypothesis is near (the flip of a plane seen by few points);
//      the known motion's own start reaches it;
//   3. bundle adjustment of all the views (Hartley & Zisserman 2004 §18.1;
//      Triggs et al. 2000) on the pixel reprojection error of the unified
//      model: the start fixed; the desired pose and the structure free
//      (metres; the desired camera's distance held when it is known; a
//      planar hypothesis' points on its plane, as the two-view estimator
//      refines a plane, since free points on a plane leave the poses a flat
//      valley); each known view's pose free but held by its kinematic prior
//      (a Gaussian term, Bishop 2006 §3.3). Levenberg–Marquardt with
//      analytic Jacobians and the points eliminated by the Schur complement,
//      as the two-view refinement (Shen–Chesi (19)–(22)). First reweighted
//      (Cauchy), then on the correspondences a chi-square test at the
//      declared noise keeps (2 degrees of freedom per view that measures
//      one, at kInlierTailProbability, the residual covariance including the
//      calibration error the fit cannot absorb), revised until they stop
//      changing. A correspondence with an outlier in any view is rejected;
//      one missing in a view takes part where it is measured;
//   4. each refined start's cost in the units of pose_estimation.h: -2 log
//      likelihood, the residuals normalized by their covariance with the
//      calibration error marginalized, the test's threshold per rejected
//      correspondence, plus the kinematic prior's share. Starts that reach
//      one minimum are one (it stands as the hypothesis that started nearest
//      it; the others say same_minimum_as), and the lowest is chosen. The
//      views separate the hypotheses when it fits the views (its cost below
//      the chi-square quantile of its residual degrees of freedom at
//      kKnownMotionFitTailProbability) and beats every other distinct
//      minimum by kAmbiguityLikelihoodRatio (a cost difference above
//      2 ln 100);
//   5. the 1-sigma uncertainty of the desired pose and of the scale from the
//      information matrix of the chosen minimum (the parameters but the
//      points, which are marginalized, with the kinematic priors) at the
//      declared noise, and with the declared calibration uncertainty
//      propagated to first order.
//
// Re-estimation during an execution uses the same function: the views are
// all those with known motion so far (probe, current, ...), the hypotheses
// the previous estimate's (KnownMotionHypothesis::refined, metric). The
// estimate in another view's frame, and a target-model problem to plan from
// it, are known_motion_views.h.
//
// Thread-safety: a pure function; safe to call concurrently.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "vsplan/core/base/result.h"
#include "vsplan/core/estimation/measurement_noise.h"
#include "vsplan/core/estimation/pose_estimation.h"
#include "vsplan/core/geometry/camera.h"

namespace vsplan {

// The pixels of one view, one per correspondence (px); nullopt where the
// feature was not measured (occluded, outside the image, lost by tracking).
using ViewPixels = std::vector<std::optional<Eigen::Vector2d>>;

// Every pixel measured.
ViewPixels MeasuredPixels(const std::vector<Eigen::Vector2d>& pixels);

// The 1-sigma error of a pose from a robot's kinematics (forward kinematics
// and the hand–eye transform): each component of the rotation vector of
// R_reported^T R_true has standard deviation rotation_deg; each component of
// t, translation_m + translation_fraction |t_start_view|. The defaults are an
// arm's: 0.05 deg, and 0.5 mm plus 1 % of the motion.
struct KinematicSigma {
  double rotation_deg = 0.05;          // > 0
  double translation_m = 0.0005;       // > 0
  double translation_fraction = 0.01;  // >= 0
};

struct KnownMotionView {
  ViewPixels pixels;
  Eigen::Matrix3d R_start_view = Eigen::Matrix3d::Identity();  // from the kinematics
  Eigen::Vector3d t_start_view_m = Eigen::Vector3d::Zero();    // metres
  KinematicSigma sigma;
};

struct KnownMotionProblem {
  CameraIntrinsics camera;  // the intrinsics the user believes
  // The errors of the pixel measurements; absent: kDefaultMeasurementNoise.
  std::optional<MeasurementNoise> measurement_noise;
  ViewPixels pixels_start;
  ViewPixels pixels_desired;
  std::vector<KnownMotionView> views;  // at least one
  // The hypotheses to start from (RelativePoseEstimate::hypotheses, or a
  // previous KnownMotionEstimate's refined ones), each with its points (one
  // per correspondence) and a translation (any unit: the scale is estimated
  // in metres per unit of it); at least one. A pure rotation (t = 0) has no
  // structure to scale and is refused.
  std::vector<PoseHypothesis> hypotheses;
  // Optional distance between the start and desired camera centres (metres).
  std::optional<double> camera_distance_m;
  // The target may have translated since the start view (a conveyor, a part
  // pushed): a known view's kinematic translation is then the camera's in
  // the world, not relative to the target, and says nothing of the latter —
  // each known view's translation is free (no prior), its rotation still
  // held by the kinematics (the target is taken not to turn). The views then
  // fix no scale: camera_distance_m is required, and the planar hypotheses
  // are separated by the known rotations and the views' own geometry
  // alone. No start from the known motion is made (its triangulation would
  // take the target's motion for parallax).
  bool target_translates = false;
};

// A known view's translation is a baseline when it exceeds this many times
// its kinematic sigma: below, it is the kinematics' noise about a pure
// rotation (one chance in about 10^3 that a pure rotation passes).
inline constexpr double kMinBaselineSigmas = 4.0;
// A known view counts when it measures this many correspondences: the
// fewest that determine the image of a plane (a homography).
inline constexpr int kMinKnownViewFeatures = 4;

enum class KnownMotionDegeneracy {
  kNone,
  kNoBaseline,      // every known view is a pure rotation of the start
  kTooFewFeatures,  // no known view measures kMinKnownViewFeatures correspondences
};
const char* KnownMotionDegeneracyName(KnownMotionDegeneracy degeneracy);  // "none", "no_baseline", ...

// A fit whose cost exceeds the chi-square quantile of its residual degrees
// of freedom at this tail does not fit the views: one true model in 10^3 is
// told so.
inline constexpr double kKnownMotionFitTailProbability = 1e-3;

// One minimum refined on all the views.
struct KnownMotionHypothesis {
  // R_initial_desired is R_start_desired, t_initial_desired t_start_desired
  // and points_initial the points in the start frame, in metres when the
  // estimate is metric (else in the hypothesis' units); plane_initial is the
  // least-squares plane of its inliers when the hypothesis had a plane; cost
  // and prior_cost as pose_estimation.h's, the prior the kinematic one;
  // rms_px over its inliers' observations in every view.
  PoseHypothesis refined;
  std::vector<bool> inliers;
  int num_inliers = 0;
  std::optional<double> metres_per_unit;  // metres per unit of the hypotheses' t (metric estimates)
  // The problem's hypothesis it was refined from; none for a minimum that
  // only the start from the known motion reached.
  std::optional<int> from_hypothesis;
  // Its refinement ended at the minimum this entry of the estimate's
  // `hypotheses` stands for.
  std::optional<int> same_minimum_as;
};

// The refined pose of a known view.
struct KnownViewEstimate {
  Eigen::Matrix3d R_start_view = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_start_view_m = Eigen::Vector3d::Zero();
  int features_measured = 0;  // correspondences with a pixel in this view
  // target_translates: how far the target had moved when this view was
  // taken, the reported translation less the refined one (start frame,
  // metres; the refined pose is the camera's relative to the target where
  // it began). Zero otherwise.
  Eigen::Vector3d target_offset_m = Eigen::Vector3d::Zero();
  // Its 1-sigma (RMS of its error; the refined translation's, calibration
  // included, and the kinematics' combined); nullopt when not estimated.
  std::optional<double> target_offset_sigma_m;
};

// 1-sigma uncertainty of the chosen minimum, from the information matrix at
// the declared noise: each figure the RMS of an error, sqrt(trace) of the
// covariance block (rotation: of the rotation vector of R_true^T R_start_desired).
struct KnownMotionUncertainty {
  double pixel_sigma_px = 0.0;             // the noise assumed
  double intrinsics_relative_sigma = 0.0;  // the calibration uncertainty assumed
  double rotation_deg = 0.0;               // noise only
  double translation_m = 0.0;              // of t_start_desired (units of t when not metric)
  std::optional<double> metres_per_unit;   // of the scale, when estimated
  // With the calibration uncertainty propagated as well (first order).
  double rotation_with_calibration_deg = 0.0;
  double translation_with_calibration_m = 0.0;
  std::optional<double> metres_per_unit_with_calibration;
};

struct KnownMotionEstimate {
  int chosen = 0;  // index into `hypotheses`
  // The chosen minimum fits the views and is the only one the data do not
  // reject: its cost is below every other distinct minimum's by
  // 2 ln kAmbiguityLikelihoodRatio. Never true on a degenerate motion with
  // several hypotheses (true with a single one, which then stands
  // unrefined).
  bool separated = false;
  // The chosen minimum fits the views: its cost is within the chi-square
  // quantile of its residual degrees of freedom at
  // kKnownMotionFitTailProbability (false when not refined).
  bool fits = false;
  KnownMotionDegeneracy degeneracy = KnownMotionDegeneracy::kNone;
  std::string reason;  // why not separated, or the degeneracy; empty otherwise
  // The problem's hypotheses in its order, each refined from its own start,
  // then any minimum that only the start from the known motion reached.
  std::vector<KnownMotionHypothesis> hypotheses;
  // The chosen hypothesis: metres when metric (the known motion or the known
  // distance fixed the scale), else in the hypothesis' units.
  Eigen::Matrix3d R_start_desired = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_start_desired = Eigen::Vector3d::Zero();
  bool metric = false;
  bool target_translates = false;             // the problem's model (KnownMotionProblem)
  std::vector<Eigen::Vector3d> points_start;  // one per correspondence (outliers fitted alone too)
  std::vector<bool> inliers;
  std::vector<int> rejected;  // measured in two views or more, and failed the test
  int num_inliers = 0;
  std::vector<KnownViewEstimate> views;               // one per known view: refined (as reported when not refined)
  std::optional<double> metres_per_unit;              // the scale found; the known one with a camera distance
  double rms_px = 0.0;                                // reprojection RMS over the inliers' observations
  int refinement_iterations = 0;                      // of the chosen hypothesis
  std::optional<KnownMotionUncertainty> uncertainty;  // none when not refined or singular
};

// Validation alone (what EstimateWithKnownMotion checks first). Errors:
// invalid_camera, invalid_measurement_noise, too_few_correspondences (fewer
// than 4, or a start or desired view that measures fewer), the pixel errors
// of pose_estimation.h, invalid_pose_prior for a kinematic pose or sigma
// ("/views/k/R_start_view", ...), invalid_scale (also a translating target
// without camera_distance_m), degenerate_geometry for a
// hypothesis that is not a finite pose with finite points, method_unsupported
// for one without translation. Preconditions (checked): every view's
// pixels and every hypothesis' points have one entry per correspondence, and
// there is at least one view and one hypothesis.
std::optional<Error> ValidateKnownMotionProblem(const KnownMotionProblem& problem);

// Fails with too_few_inliers when no hypothesis keeps 4 correspondences of
// the start and of the desired view through the chi-square test.
Result<KnownMotionEstimate> EstimateWithKnownMotion(const KnownMotionProblem& problem,
                                                    const EstimationOptions& options = {});

}  // namespace vsplan
