// Estimation with a view of known motion against the ground truth of
// synthetic scenes (core/sim): a planar target seen from the start and the
// desired camera is ambiguous (two hypotheses); a short lateral probe whose
// motion the robot's kinematics report (with their noise) separates them,
// picks the true one, fixes the metric scale, and reports an uncertainty the
// errors bear out. Then the degenerate probes, outliers, missing features, a
// general scene, re-estimation from a later view and the input errors.

#include "vsplan/core/estimation/known_motion_estimation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "vsplan/core/estimation/known_motion_views.h"
#include "vsplan/core/estimation/pose_estimation.h"
#include "vsplan/core/geometry/rotation.h"
#include "vsplan/core/sim/synthetic_scene.h"

namespace vsplan {
namespace {

constexpr double kRadiansPerDegree = M_PI / 180.0;

// A class of scenes: the points of the target, the lens, the pixel noise and
// the calibration error (each of fx, fy, cx, cy and xi off by a uniform
// relative error within +-intrinsics_error, cx and cy relative to fx and fy,
// as MeasurementNoise defines them).
struct SceneClass {
  int points = 12;
  double xi = 0.0;
  double noise_px = 0.3;
  double intrinsics_error = 0.0;
  bool planar = true;
};

// The lateral probe: a tenth of the target distance, the upper end of what
// a short probe moves (docs/closed_loop.md).
constexpr double kProbeRatio = 0.1;

std::string Name(const SceneClass& c) {
  char name[96];
  std::snprintf(name, sizeof(name), "%d points, xi %.1f, %.1f px, %.0f %% intrinsics", c.points, c.xi, c.noise_px,
                100.0 * c.intrinsics_error);
  return name;
}

// The noise a user declares: the truth's, and 0.3 px for noise-free pixels
// (a sigma must be positive, and a sub-pixel detector claims no better). The
// calibration sigma of a uniform error within +-e is e / sqrt(3).
MeasurementNoise DeclaredNoise(const SceneClass& c) {
  constexpr double kDeclaredFloorPx = 0.3;
  return {std::max(c.noise_px, kDeclaredFloorPx), c.intrinsics_error / std::sqrt(3.0)};
}

CameraIntrinsics PerturbedCamera(const CameraIntrinsics& truth, double error, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-error, error);
  CameraIntrinsics believed = truth;
  believed.fx = truth.fx * (1.0 + u(*rng));
  believed.fy = truth.fy * (1.0 + u(*rng));
  believed.cx = truth.cx + u(*rng) * truth.fx;
  believed.cy = truth.cy + u(*rng) * truth.fy;
  believed.xi = truth.xi * (1.0 + u(*rng));
  return believed;
}

// The smallest rotation that turns the optical axis onto `forward`.
Eigen::Matrix3d LookAlong(const Eigen::Vector3d& forward) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), forward).toRotationMatrix();
}

// One scene of a class with its two-view estimate.
struct Trial {
  SyntheticScene scene;
  EstimationProblem two_view;
  RelativePoseEstimate estimate;
  std::mt19937_64 rng;
  Eigen::Vector3d target_center_m = Eigen::Vector3d::Zero();
};

std::optional<Trial> MakeTrial(const SceneClass& c, std::uint64_t seed) {
  RandomSceneOptions options;
  options.min_points = options.max_points = c.points;
  options.planar_probability = c.planar ? 1.0 : 0.0;
  options.max_xi = 0.0;
  options.max_noise_px = 0.0;
  options.max_focal_error = 0.0;
  Trial trial{GenerateRandomScene(seed, options), {}, {}, std::mt19937_64(seed * 7919 + 17), {}};
  SyntheticScene& scene = trial.scene;
  if (c.xi > 0.0) {
    // The same resolution at the centre: a ray at angle a images at
    // f sin(a) / (cos(a) + xi), about f a / (1 + xi).
    scene.camera_true.xi = c.xi;
    scene.camera_true.fx *= 1.0 + c.xi;
    scene.camera_true.fy *= 1.0 + c.xi;
  }
  scene.camera_estimate = PerturbedCamera(scene.camera_true, c.intrinsics_error, &trial.rng);
  scene.noise = {c.noise_px > 0.0 ? NoiseDistribution::kGaussian : NoiseDistribution::kNone, c.noise_px, seed};
  scene.camera_distance_m.reset();
  const Result<EstimationProblem> problem = RenderEstimationProblem(scene);
  if (!problem.ok()) return std::nullopt;
  trial.two_view = *problem;
  trial.two_view.measurement_noise = DeclaredNoise(c);
  const Result<RelativePoseEstimate> estimate = EstimateRelativePose(trial.two_view);
  if (!estimate.ok()) return std::nullopt;
  trial.estimate = *estimate;
  for (const Eigen::Vector3d& p : scene.points_initial_m) trial.target_center_m += p / scene.points_initial_m.size();
  return trial;
}

struct TruePose {
  Eigen::Matrix3d R_start_view = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_start_view_m = Eigen::Vector3d::Zero();
};

// A lateral probe of `ratio` times the target distance, looking at the
// target's centre, in the direction of the start image plane along which
// the hypotheses' planes differ most (w = n / d of the first two): the
// choice a probe planner can make from the hypotheses alone.
TruePose LateralProbe(const Trial& trial, double ratio) {
  Eigen::Vector3d lateral = Eigen::Vector3d::UnitX();
  const std::vector<PoseHypothesis>& hypotheses = trial.estimate.hypotheses;
  if (hypotheses.size() >= 2 && hypotheses[0].plane_initial && hypotheses[1].plane_initial) {
    const auto w = [](const ScenePlane& plane) { return Eigen::Vector3d(plane.normal / plane.distance); };
    const Eigen::Vector3d difference = w(*hypotheses[0].plane_initial) - w(*hypotheses[1].plane_initial);
    if (difference.head<2>().norm() > 1e-9) lateral << difference.head<2>().normalized(), 0.0;
  }
  const Eigen::Vector3d t = ratio * trial.target_center_m.z() * lateral;
  return {LookAlong(trial.target_center_m - t), t};
}

// The view the robot reports at `truth`: the true camera's pixels with the
// scene's noise (missing where a point leaves the image), and the pose its
// kinematics report, off by a draw of their sigma.
KnownMotionView ReportView(Trial* trial, const TruePose& truth, const KinematicSigma& sigma = {}) {
  const UnifiedCamera camera(trial->scene.camera_true);
  std::normal_distribution<double> normal(0.0, 1.0);
  KnownMotionView view;
  view.sigma = sigma;
  for (const Eigen::Vector3d& p : trial->scene.points_initial_m) {
    const auto pixel = camera.Project(truth.R_start_view.transpose() * (p - truth.t_start_view_m));
    const double du = trial->scene.noise.magnitude_px * normal(trial->rng);
    const double dv = trial->scene.noise.magnitude_px * normal(trial->rng);
    const bool seen = pixel && camera.IsInImage(*pixel + Eigen::Vector2d(du, dv));
    view.pixels.push_back(seen ? std::optional<Eigen::Vector2d>(*pixel + Eigen::Vector2d(du, dv)) : std::nullopt);
  }
  Eigen::Vector3d rotation_error, translation_error;
  const double translation_sigma = sigma.translation_m + sigma.translation_fraction * truth.t_start_view_m.norm();
  for (int i = 0; i < 3; ++i) rotation_error(i) = sigma.rotation_deg * kRadiansPerDegree * normal(trial->rng);
  for (int i = 0; i < 3; ++i) translation_error(i) = translation_sigma * normal(trial->rng);
  view.R_start_view = truth.R_start_view * ExpSO3(rotation_error);
  view.t_start_view_m = truth.t_start_view_m + translation_error;
  return view;
}

double TranslationSigmaOf(const KnownMotionView& view) {
  return view.sigma.translation_m + view.sigma.translation_fraction * view.t_start_view_m.norm();
}

KnownMotionProblem ProblemOf(const Trial& trial, std::vector<KnownMotionView> views) {
  KnownMotionProblem problem;
  problem.camera = trial.two_view.camera;
  problem.measurement_noise = trial.two_view.measurement_noise;
  problem.pixels_start = MeasuredPixels(trial.two_view.pixels_initial);
  problem.pixels_desired = MeasuredPixels(trial.two_view.pixels_desired);
  problem.views = std::move(views);
  problem.hypotheses = trial.estimate.hypotheses;
  return problem;
}

// The minimum of the true basin: the same problem refined from the truth
// (what any estimator can reach on these pixels; check_estimate.py's bound).
// The true points are put on the rays of the believed camera at their true
// depths, so that the start is consistent with the intrinsics believed as
// every hypothesis is.
PoseHypothesis TrueMinimum(const Trial& trial, KnownMotionProblem problem) {
  const UnifiedCamera believed(problem.camera);
  std::vector<Eigen::Vector3d> points;
  for (size_t j = 0; j < trial.scene.points_initial_m.size(); ++j) {
    points.push_back(trial.scene.points_initial_m[j].norm() * *believed.BackProject(*problem.pixels_start[j]));
  }
  PoseHypothesis truth{trial.scene.R_initial_desired, trial.scene.t_initial_desired_m, 0.0, 0.0, 0.0, points};
  if (trial.estimate.hypotheses.front().plane_initial) {
    const Eigen::Vector3d& a = points[0];
    const Eigen::Vector3d n = (points[1] - a).cross(points[2] - a);
    const Eigen::Vector3d normal = n.dot(a) < 0.0 ? Eigen::Vector3d(-n.normalized()) : n.normalized();
    truth.plane_initial = ScenePlane{normal, normal.dot(a)};
  }
  problem.hypotheses = {truth};
  const Result<KnownMotionEstimate> estimate = EstimateWithKnownMotion(problem);
  EXPECT_TRUE(estimate.ok());
  return estimate.ok() ? estimate->hypotheses.front().refined : truth;
}

double Rms(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += v * v;
  return x.empty() ? 0.0 : std::sqrt(sum / x.size());
}

// What a class of scenes showed.
struct ClassStats {
  int scenes = 0;           // drawn and estimated from two views
  int ambiguous = 0;        // of which the two-view estimate was ambiguous (the ones probed)
  int separated_true = 0;   // probed, separated, the chosen minimum the true basin's
  int separated_wrong = 0;  // probed, separated on another minimum
  int refused = 0;          // EstimateWithKnownMotion failed
  std::vector<double> rotation_normalized, translation_normalized, scale_normalized;  // error / sigma
};

// The chosen minimum is the true basin's: within the larger of 1 degree and
// its own 1-sigma of the truth's refinement (the SameMinimum of the
// estimator).
constexpr double kSameMinimumDeg = 1.0;

constexpr int kAmbiguousScenesPerClass = 50;
constexpr int kMaxDrawsPerClass = 400;

ClassStats RunClass(const SceneClass& c, std::uint64_t first_seed) {
  ClassStats stats;
  for (int draw = 0; draw < kMaxDrawsPerClass && stats.ambiguous < kAmbiguousScenesPerClass; ++draw) {
    std::optional<Trial> trial = MakeTrial(c, first_seed + draw);
    if (!trial) continue;
    ++stats.scenes;
    if (!trial->estimate.ambiguous) continue;
    ++stats.ambiguous;
    const KnownMotionProblem problem = ProblemOf(*trial, {ReportView(&*trial, LateralProbe(*trial, kProbeRatio))});
    const Result<KnownMotionEstimate> estimate = EstimateWithKnownMotion(problem);
    if (!estimate.ok() || !estimate->uncertainty) {
      ++stats.refused;
      continue;
    }
    if (!estimate->separated) continue;
    const KnownMotionUncertainty& u = *estimate->uncertainty;
    const PoseHypothesis true_minimum = TrueMinimum(*trial, problem);
    const bool right = RotationErrorDeg(estimate->R_start_desired, true_minimum.R_initial_desired) <=
                       std::max(kSameMinimumDeg, u.rotation_with_calibration_deg);
    if (!right) {
      ++stats.separated_wrong;
      continue;
    }
    ++stats.separated_true;
    const SyntheticScene& scene = trial->scene;
    const double unit = trial->estimate.hypotheses.front().t_initial_desired.norm();
    stats.rotation_normalized.push_back(RotationErrorDeg(estimate->R_start_desired, scene.R_initial_desired) /
                                        u.rotation_with_calibration_deg);
    stats.translation_normalized.push_back((estimate->t_start_desired - scene.t_initial_desired_m).norm() /
                                           u.translation_with_calibration_m);
    stats.scale_normalized.push_back((*estimate->metres_per_unit - scene.t_initial_desired_m.norm() / unit) /
                                     *u.metres_per_unit_with_calibration);
  }
  return stats;
}

// The bar each class must reach: the share of its ambiguous scenes that the
// probe separates on the true minimum (the rest are reported not separated,
// with the reason; the measured rates are in the table the test prints).
// Twelve points and six at no more than 0.3 px separate in nearly every
// scene. At 1 px, and with the calibration 5 % off (which the wrong
// hypothesis can partly explain, and whose first-order model the fit test
// holds against), fewer: the cost difference falls below 2 ln 100 and the
// estimator says so. Four points leave the desired view's pose on their
// plane two-fold (the planar pose ambiguity of Schweighofer & Pinz 2006: a
// known plane of four points fits a second pose within the noise), which no
// probe of the start can settle.
double SeparationBar(const SceneClass& c) {
  if (c.points >= 12) return c.intrinsics_error > 0.0 ? 0.85 : 0.95;
  if (c.points >= 6) return c.noise_px <= 0.3 && c.intrinsics_error == 0.0 ? 0.95 : 0.75;
  return 0.45;
}

// The reported sigma against the errors: over the scenes separated on the
// true minimum, the RMS of error / sigma is about 1 when the declared noise
// is the truth's. The band allows the sampling spread of 40-50 scenes (the
// RMS of a three-dimensional error, rotation or translation, about +-15 %
// at two standard deviations; of the one-dimensional scale about +-20 %) and
// the first-order propagation of a calibration error within 5 %. With four
// points the errors reach several degrees, where a first-order sigma falls
// short: only an upper bound. Noise-free pixels declared at 0.3 px give a
// sigma the errors stay well below: an upper bound too.
struct NormalizedRmsBand {
  double min;
  double max;
};
constexpr NormalizedRmsBand kPoseBand{0.7, 1.4};
constexpr NormalizedRmsBand kScaleBand{0.6, 1.5};
constexpr double kMaxNormalizedRmsFourPoints = 1.75;

// A separation on another minimum than the true one: the data (with their
// calibration error) favour it by more than 2 ln 100, or no start reached
// the true one. At most this many per class, and this share over all.
constexpr int kMaxWrongPerClass = 2;
constexpr double kMaxWrongShare = 0.005;

std::vector<SceneClass> AllClasses() {
  std::vector<SceneClass> classes;
  for (int points : {4, 6, 12})
    for (double xi : {0.0, 0.9, 1.2})
      for (double noise : {0.0, 0.3, 1.0})
        for (double error : {0.0, 0.05}) classes.push_back({points, xi, noise, error, true});
  return classes;
}

TEST(KnownMotionEstimation, LateralProbeSeparatesThePlanarHypotheses) {
  int probed = 0, wrong = 0;
  std::uint64_t seed = 100000;
  for (const SceneClass& c : AllClasses()) {
    const ClassStats s = RunClass(c, seed);
    seed += 1000;
    const double rate = static_cast<double>(s.separated_true) / std::max(s.ambiguous, 1);
    std::printf(
        "%-42s ambiguous %2d of %3d; separated on the true minimum %2d (%3.0f %%), on another %d; "
        "RMS error/sigma rotation %.2f translation %.2f scale %.2f\n",
        Name(c).c_str(), s.ambiguous, s.scenes, s.separated_true, 100.0 * rate, s.separated_wrong,
        Rms(s.rotation_normalized), Rms(s.translation_normalized), Rms(s.scale_normalized));
    probed += s.ambiguous;
    wrong += s.separated_wrong;
    EXPECT_EQ(s.ambiguous, kAmbiguousScenesPerClass) << Name(c) << ": the class must exercise the ambiguity";
    EXPECT_EQ(s.refused, 0) << Name(c);
    EXPECT_GE(rate, SeparationBar(c)) << Name(c);
    EXPECT_LE(s.separated_wrong, kMaxWrongPerClass) << Name(c);
    const std::pair<const std::vector<double>*, NormalizedRmsBand> checks[] = {
        {&s.rotation_normalized, kPoseBand}, {&s.translation_normalized, kPoseBand}, {&s.scale_normalized, kScaleBand}};
    for (const auto& [normalized, band] : checks) {
      const double rms = Rms(*normalized);
      if (c.points == 4) {
        EXPECT_LE(rms, kMaxNormalizedRmsFourPoints) << Name(c);
      } else {
        EXPECT_LE(rms, band.max) << Name(c);
        if (c.noise_px > 0.0) {
          EXPECT_GE(rms, band.min) << Name(c);
        }
      }
    }
  }
  std::printf("separated on another minimum than the true one: %d of %d probed scenes\n", wrong, probed);
  EXPECT_LE(wrong, kMaxWrongShare * probed);
}

// One ambiguous scene of a class: the first seed from `seed` whose two-view
// estimate is ambiguous.
Trial AmbiguousTrial(const SceneClass& c, std::uint64_t* seed) {
  for (;; ++*seed) {
    std::optional<Trial> trial = MakeTrial(c, *seed);
    if (trial && trial->estimate.ambiguous) return std::move(*trial);
  }
}

constexpr int kScenes = 20;

// An ambiguous scene of twelve points at 0.3 px and its lateral probe.
struct Probed {
  Trial trial;
  KnownMotionView view;
};

Probed ProbeAmbiguous(std::uint64_t* seed, const SceneClass& c = {12, 0.0, 0.3, 0.0}) {
  Trial trial = AmbiguousTrial(c, seed);
  KnownMotionView view = ReportView(&trial, LateralProbe(trial, kProbeRatio));
  return {std::move(trial), std::move(view)};
}

// A probe that only rotates the camera (5 degrees, about a random axis)
// shows no parallax: every planar hypothesis predicts its image, and the
// scale stays unknown. Said so, with the hypotheses as given.
TEST(KnownMotionEstimation, PureRotationProbeIsNotSeparated) {
  const SceneClass c{12, 0.0, 0.3, 0.0};
  std::uint64_t seed = 200000;
  for (int scene = 0; scene < kScenes; ++scene, ++seed) {
    Trial trial = AmbiguousTrial(c, &seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    const Eigen::Vector3d axis = Eigen::Vector3d(normal(trial.rng), normal(trial.rng), normal(trial.rng)).normalized();
    const KnownMotionView view = ReportView(&trial, {ExpSO3(5.0 * kRadiansPerDegree * axis), Eigen::Vector3d::Zero()});
    const Result<KnownMotionEstimate> estimate = EstimateWithKnownMotion(ProblemOf(trial, {view}));
    ASSERT_TRUE(estimate.ok()) << estimate.error().message;
    EXPECT_FALSE(estimate->separated);
    EXPECT_EQ(estimate->degeneracy, KnownMotionDegeneracy::kNoBaseline);
    EXPECT_NE(estimate->reason.find("pure rotation"), std::string::npos) << estimate->reason;
    EXPECT_FALSE(estimate->metric);
    EXPECT_FALSE(estimate->metres_per_unit.has_value());
    ASSERT_EQ(estimate->hypotheses.size(), trial.estimate.hypotheses.size());
    for (size_t h = 0; h < estimate->hypotheses.size(); ++h) {
      EXPECT_EQ(estimate->hypotheses[h].refined.R_initial_desired, trial.estimate.hypotheses[h].R_initial_desired);
      EXPECT_EQ(estimate->hypotheses[h].refined.cost, trial.estimate.hypotheses[h].cost);
    }
  }
}

TEST(KnownMotionEstimation, ProbeSeeingTooFewFeaturesIsNotSeparated) {
  std::uint64_t seed = 210000;
  auto [trial, view] = ProbeAmbiguous(&seed);
  for (size_t j = kMinKnownViewFeatures - 1; j < view.pixels.size(); ++j) view.pixels[j].reset();
  const Result<KnownMotionEstimate> estimate = EstimateWithKnownMotion(ProblemOf(trial, {view}));
  ASSERT_TRUE(estimate.ok()) << estimate.error().message;
  EXPECT_FALSE(estimate->separated);
  EXPECT_EQ(estimate->degeneracy, KnownMotionDegeneracy::kTooFewFeatures);
  EXPECT_EQ(estimate->views.front().features_measured, kMinKnownViewFeatures - 1);
}

// The estimate of a separated probe is on the true minimum and within a few
// sigma of the truth.
constexpr double kMaxErrorSigmas = 4.0;

void ExpectSeparatedNearTheTruth(const Trial& trial, const KnownMotionEstimate& estimate) {
  EXPECT_TRUE(estimate.separated) << estimate.reason;
  EXPECT_TRUE(estimate.fits);
  ASSERT_TRUE(estimate.uncertainty.has_value());
  EXPECT_LE(RotationErrorDeg(estimate.R_start_desired, trial.scene.R_initial_desired),
            kMaxErrorSigmas * estimate.uncertainty->rotation_with_calibration_deg);
  EXPECT_LE((estimate.t_start_desired - trial.scene.t_initial_desired_m).norm(),
            kMaxErrorSigmas * estimate.uncertainty->translation_with_calibration_m);
}

// One correspondence's probe pixel moved 40 px (a tracking error): it is
// rejected, and the estimate is as without it.
TEST(KnownMotionEstimation, OutlierInTheProbeIsRejected) {
  constexpr double kDisplacementPx = 40.0;
  std::uint64_t seed = 220000;
  for (int scene = 0; scene < kScenes; ++scene, ++seed) {
    auto [trial, view] = ProbeAmbiguous(&seed);
    const int outlier = scene % 12;
    if (!view.pixels[outlier]) continue;
    const double u = view.pixels[outlier]->x();
    view.pixels[outlier]->x() = u + (u + kDisplacementPx < trial.two_view.camera.width - 1 ? 1 : -1) * kDisplacementPx;
    const Result<KnownMotionEstimate> estimate = EstimateWithKnownMotion(ProblemOf(trial, {view}));
    ASSERT_TRUE(estimate.ok()) << estimate.error().message;
    EXPECT_EQ(estimate->rejected, std::vector<int>{outlier}) << "seed " << seed;
    EXPECT_FALSE(estimate->inliers[outlier]);
    ExpectSeparatedNearTheTruth(trial, *estimate);
  }
}

// A mismatched correspondence between the start and the desired view (its
// desired pixel 47 px off): the two-view estimate rejects it, and so do the
// views of known motion.
TEST(KnownMotionEstimation, MismatchedCorrespondenceIsRejected) {
  std::uint64_t seed = 230000;
  int checked = 0;
  for (int scene = 0; scene < kScenes; ++scene, ++seed) {
    Trial trial = AmbiguousTrial({12, 0.0, 0.3, 0.0}, &seed);
    const int outlier = 3;
    EstimationProblem mismatched = trial.two_view;
    mismatched.pixels_desired[outlier] += Eigen::Vector2d(40.0, -25.0);
    if (!UnifiedCamera(mismatched.camera).IsInImage(mismatched.pixels_desired[outlier])) continue;
    const Result<RelativePoseEstimate> two_view = EstimateRelativePose(mismatched);
    if (!two_view.ok() || !two_view->ambiguous) continue;
    ++checked;
    trial.two_view = mismatched;
    trial.estimate = *two_view;
    const KnownMotionView view = ReportView(&trial, LateralProbe(trial, kProbeRatio));
    const Result<KnownMotionEstimate> estimate = EstimateWithKnownMotion(ProblemOf(trial, {view}));
    ASSERT_TRUE(estimate.ok()) << estimate.error().message;
    EXPECT_EQ(estimate->rejected, std::vector<int>{outlier}) << "seed " << seed;
    ExpectSeparatedNearTheTruth(trial, *estimate);
  }
  EXPECT_GE(checked, kScenes / 2);
}

// Three of twelve features occluded in the probe: they take part where they
// are measured (start and desired), and their points are still found.
TEST(KnownMotionEstimation, FeaturesMissingInTheProbeAreHandled) {
  constexpr double kMaxPointErrorSigmas = 4.0;
  std::uint64_t seed = 240000;
  for (int scene = 0; scene < kScenes; ++scene, ++seed) {
    auto [trial, view] = ProbeAmbiguous(&seed);
    const std::vector<int> occluded = {1, 5, 9};
    for (int j : occluded) view.pixels[j].reset();
    const Result<KnownMotionEstimate> estimate = EstimateWithKnownMotion(ProblemOf(trial, {view}));
    ASSERT_TRUE(estimate.ok()) << estimate.error().message;
    ExpectSeparatedNearTheTruth(trial, *estimate);
    EXPECT_LE(estimate->views.front().features_measured, 9);
    for (int j : occluded) {
      EXPECT_TRUE(estimate->inliers[j]) << j;
      // A point's error is about the translation's, scaled by its distance.
      const double scale = trial.scene.points_initial_m[j].norm() / trial.scene.t_initial_desired_m.norm();
      EXPECT_LE((estimate->points_start[j] - trial.scene.points_initial_m[j]).norm(),
                kMaxPointErrorSigmas * std::max(1.0, scale) * estimate->uncertainty->translation_with_calibration_m)
          << "seed " << seed << " point " << j;
    }
  }
}

// A general scene (no plane): the two-view estimate has one hypothesis, and
// the known view only refines it: the same minimum or a better one, with the
// metric scale, and an uncertainty the errors bear out.
TEST(KnownMotionEstimation, GeneralSceneIsRefined) {
  const SceneClass c{12, 0.0, 0.3, 0.0, /*planar=*/false};
  std::vector<double> two_view_errors, known_motion_errors, rotation_normalized, scale_normalized;
  for (std::uint64_t seed = 250000; known_motion_errors.size() < 50; ++seed) {
    std::optional<Trial> trial = MakeTrial(c, seed);
    if (!trial || trial->estimate.ambiguous) continue;
    const KnownMotionView view = ReportView(&*trial, LateralProbe(*trial, kProbeRatio));
    const Result<KnownMotionEstimate> estimate = EstimateWithKnownMotion(ProblemOf(*trial, {view}));
    ASSERT_TRUE(estimate.ok()) << estimate.error().message;
    EXPECT_TRUE(estimate->separated) << estimate->reason;
    EXPECT_FALSE(estimate->hypotheses.front().refined.plane_initial.has_value());
    ASSERT_TRUE(estimate->uncertainty.has_value());
    const SyntheticScene& scene = trial->scene;
    two_view_errors.push_back(RotationErrorDeg(trial->estimate.R_initial_desired, scene.R_initial_desired));
    known_motion_errors.push_back(RotationErrorDeg(estimate->R_start_desired, scene.R_initial_desired));
    rotation_normalized.push_back(known_motion_errors.back() / estimate->uncertainty->rotation_deg);
    scale_normalized.push_back((*estimate->metres_per_unit - scene.t_initial_desired_m.norm()) /
                               *estimate->uncertainty->metres_per_unit);
  }
  const auto median = [](std::vector<double> x) {
    std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
    return x[x.size() / 2];
  };
  std::printf(
      "general scenes: median rotation error two views %.3f deg, with the probe %.3f deg; RMS error/sigma "
      "rotation %.2f scale %.2f\n",
      median(two_view_errors), median(known_motion_errors), Rms(rotation_normalized), Rms(scale_normalized));
  EXPECT_LE(median(known_motion_errors), median(two_view_errors));
  EXPECT_GE(Rms(rotation_normalized), kPoseBand.min);
  EXPECT_LE(Rms(rotation_normalized), kPoseBand.max);
  EXPECT_GE(Rms(scale_normalized), kScaleBand.min);
  EXPECT_LE(Rms(scale_normalized), kScaleBand.max);
}

// Noise-free pixels, exact intrinsics and kinematics: the truth, to the
// refinement's tolerance (the analytic Jacobians are right).
TEST(KnownMotionEstimation, NoiseFreeViewsRecoverTheTruth) {
  const SceneClass c{6, 0.9, 0.0, 0.0};
  std::uint64_t seed = 260000;
  for (int scene = 0; scene < kScenes; ++scene, ++seed) {
    Trial trial = AmbiguousTrial(c, &seed);
    KnownMotionProblem problem = ProblemOf(trial, {ReportView(&trial, LateralProbe(trial, kProbeRatio))});
    const TruePose probe = LateralProbe(trial, kProbeRatio);
    problem.views.front().R_start_view = probe.R_start_view;
    problem.views.front().t_start_view_m = probe.t_start_view_m;
    problem.measurement_noise = MeasurementNoise{0.01, 0.0};
    const Result<KnownMotionEstimate> estimate = EstimateWithKnownMotion(problem);
    ASSERT_TRUE(estimate.ok()) << estimate.error().message;
    EXPECT_TRUE(estimate->separated) << estimate->reason;
    EXPECT_LT(RotationErrorDeg(estimate->R_start_desired, trial.scene.R_initial_desired), 1e-6) << "seed " << seed;
    EXPECT_LT((estimate->t_start_desired - trial.scene.t_initial_desired_m).norm(), 1e-8) << "seed " << seed;
    EXPECT_NEAR(*estimate->metres_per_unit, trial.scene.t_initial_desired_m.norm(), 1e-8);
    for (size_t j = 0; j < trial.scene.points_initial_m.size(); ++j) {
      EXPECT_LT((estimate->points_start[j] - trial.scene.points_initial_m[j]).norm(), 1e-8) << j;
    }
    ASSERT_TRUE(estimate->hypotheses[estimate->chosen].refined.plane_initial.has_value());
  }
}

// A known camera distance holds the scale: the desired camera stays at it.
TEST(KnownMotionEstimation, KnownDistanceHoldsTheScale) {
  std::uint64_t seed = 270000;
  auto [trial, view] = ProbeAmbiguous(&seed);
  KnownMotionProblem problem = ProblemOf(trial, {view});
  problem.camera_distance_m = trial.scene.t_initial_desired_m.norm();
  const Result<KnownMotionEstimate> estimate = EstimateWithKnownMotion(problem);
  ASSERT_TRUE(estimate.ok()) << estimate.error().message;
  ExpectSeparatedNearTheTruth(trial, *estimate);
  EXPECT_TRUE(estimate->metric);
  EXPECT_NEAR(estimate->t_start_desired.norm(), *problem.camera_distance_m, 1e-12);
  EXPECT_NEAR(*estimate->metres_per_unit, *problem.camera_distance_m, 1e-12);
  EXPECT_FALSE(estimate->uncertainty->metres_per_unit.has_value());
}

// The target translated by 3 % of its distance (across the view) between
// the start and the probe — a conveyor, a part pushed: the kinematics report
// the camera in the world, the probe's pixels see it relative to the moved
// target. On a still target the views and the kinematics disagree far beyond
// their noise: no fit. On a translating target (the kinematic rotation only,
// the stated distance the scale) the probe still separates the hypotheses,
// on the true minimum, and the offset it finds is the target's.
TEST(KnownMotionEstimation, ATargetThatTranslatedDuringTheProbeIsSettledByTheRotationAndTheDistance) {
  std::uint64_t seed = 275000;
  int separated = 0, wrong = 0, still_fits = 0;
  for (int scene = 0; scene < kScenes; ++scene, ++seed) {
    Trial trial = AmbiguousTrial({12, 0.0, 0.3, 0.0}, &seed);
    const Eigen::Vector3d offset_m = 0.03 * trial.target_center_m.z() * Eigen::Vector3d(0.6, 0.8, 0.0);
    const TruePose probe = LateralProbe(trial, kProbeRatio);
    // The pixels of the camera relative to the moved target; the kinematics
    // report its pose in the world.
    KnownMotionView view = ReportView(&trial, {probe.R_start_view, probe.t_start_view_m - offset_m});
    view.t_start_view_m += offset_m;
    KnownMotionProblem problem = ProblemOf(trial, {view});
    problem.camera_distance_m = trial.scene.t_initial_desired_m.norm();
    const Result<KnownMotionEstimate> still = EstimateWithKnownMotion(problem);
    ASSERT_TRUE(still.ok()) << still.error().message;
    still_fits += still->fits ? 1 : 0;
    problem.target_translates = true;
    const Result<KnownMotionEstimate> translating = EstimateWithKnownMotion(problem);
    ASSERT_TRUE(translating.ok()) << translating.error().message;
    EXPECT_TRUE(translating->target_translates);
    EXPECT_TRUE(translating->fits) << "seed " << seed;
    if (!translating->separated) continue;
    ++separated;
    const bool on_truth = RotationErrorDeg(translating->R_start_desired, trial.scene.R_initial_desired) <=
                          kMaxErrorSigmas * translating->uncertainty->rotation_with_calibration_deg;
    if (!on_truth) {
      ++wrong;
      continue;
    }
    ExpectSeparatedNearTheTruth(trial, *translating);
    EXPECT_LT((translating->views.front().target_offset_m - offset_m).norm(), 0.25 * offset_m.norm())
        << "seed " << seed;
  }
  std::printf(
      "a target translated during the probe: the still model fits %d of %d; the translating one "
      "separates %d, %d on another minimum\n",
      still_fits, kScenes, separated, wrong);
  // A lateral probe's known translation absorbs a small offset in the
  // rare scene; the rest refute a still target.
  EXPECT_LE(still_fits, kScenes / 10);
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(separated, kScenes * 3 / 4);
}

TEST(KnownMotionEstimation, ATranslatingTargetNeedsAStatedDistance) {
  std::uint64_t seed = 276000;
  auto [trial, view] = ProbeAmbiguous(&seed);
  KnownMotionProblem problem = ProblemOf(trial, {view});
  problem.target_translates = true;
  const Result<KnownMotionEstimate> estimate = EstimateWithKnownMotion(problem);
  ASSERT_FALSE(estimate.ok());
  EXPECT_EQ(estimate.error().code, ErrorCode::kInvalidScale);
  EXPECT_EQ(estimate.error().field, "/camera_distance_m");
}

// Pixels with 1 px of noise declared at 0.1 px: no minimum fits, and the
// estimator says so rather than separate.
TEST(KnownMotionEstimation, NoiseDeclaredTooLowDoesNotFit) {
  std::uint64_t seed = 280000;
  auto [trial, view] = ProbeAmbiguous(&seed, {12, 0.0, 1.0, 0.0});
  KnownMotionProblem problem = ProblemOf(trial, {view});
  problem.measurement_noise = MeasurementNoise{0.1, 0.0};
  const Result<KnownMotionEstimate> estimate = EstimateWithKnownMotion(problem);
  ASSERT_TRUE(estimate.ok()) << estimate.error().message;
  EXPECT_FALSE(estimate->separated);
  EXPECT_FALSE(estimate->fits);
  EXPECT_NE(estimate->reason.find("does not fit"), std::string::npos) << estimate->reason;
}

// During an execution: the probe, then a view halfway to the desired pose.
// The re-estimate from both (started from the probe's estimate) in the
// current view's frame is the truth within its sigma, and the target-model
// problem built from it gives EstimateRelativePose the same pose.
TEST(KnownMotionEstimation, ReEstimatesFromALaterView) {
  std::uint64_t seed = 290000;
  for (int scene = 0; scene < kScenes; ++scene, ++seed) {
    Trial trial = AmbiguousTrial({12, 0.9, 0.3, 0.0}, &seed);
    const KnownMotionView probe = ReportView(&trial, LateralProbe(trial, kProbeRatio));
    const Result<KnownMotionEstimate> first = EstimateWithKnownMotion(ProblemOf(trial, {probe}));
    ASSERT_TRUE(first.ok()) << first.error().message;
    ASSERT_TRUE(first->separated) << first->reason;
    const SyntheticScene& truth = trial.scene;
    const TruePose halfway{ExpSO3(0.5 * LogSO3(truth.R_initial_desired)), 0.5 * truth.t_initial_desired_m};
    const KnownMotionView current = ReportView(&trial, halfway);
    KnownMotionProblem problem = ProblemOf(trial, {probe, current});
    problem.hypotheses = {first->hypotheses[first->chosen].refined};
    const Result<KnownMotionEstimate> again = EstimateWithKnownMotion(problem);
    ASSERT_TRUE(again.ok()) << again.error().message;
    ASSERT_TRUE(again->separated) << again->reason;
    ASSERT_TRUE(again->uncertainty.has_value());
    EXPECT_LE(again->uncertainty->rotation_with_calibration_deg, first->uncertainty->rotation_with_calibration_deg);
    const KnownViewEstimate& refined_current = again->views.back();
    const EstimateInView in_view = ExpressInView(*again, refined_current.R_start_view, refined_current.t_start_view_m);
    const Eigen::Matrix3d R_current_desired = halfway.R_start_view.transpose() * truth.R_initial_desired;
    const Eigen::Vector3d t_current_desired =
        halfway.R_start_view.transpose() * (truth.t_initial_desired_m - halfway.t_start_view_m);
    // The current pose's own error adds to the desired one's.
    const double sigma_deg = again->uncertainty->rotation_with_calibration_deg + current.sigma.rotation_deg;
    EXPECT_LE(RotationErrorDeg(in_view.R_view_desired, R_current_desired), kMaxErrorSigmas * sigma_deg);
    EXPECT_LE((in_view.t_view_desired - t_current_desired).norm(),
              kMaxErrorSigmas * (again->uncertainty->translation_with_calibration_m + TranslationSigmaOf(current)));
    const Result<TargetModelProblem> target = TargetModelProblemInView(
        *again, problem.camera, current.pixels, problem.pixels_desired, problem.measurement_noise);
    ASSERT_TRUE(target.ok()) << target.error().message;
    const Result<RelativePoseEstimate> planned_from = EstimateRelativePose(target->problem);
    ASSERT_TRUE(planned_from.ok()) << planned_from.error().message;
    EXPECT_EQ(planned_from->method, EstimationMethod::kPnp);
    EXPECT_LE(RotationErrorDeg(planned_from->R_initial_desired, in_view.R_view_desired), kMaxErrorSigmas * sigma_deg);
  }
}

TEST(KnownMotionEstimation, TargetModelNeedsAMetricEstimate) {
  KnownMotionEstimate estimate;
  estimate.points_start.assign(4, Eigen::Vector3d(0.0, 0.0, 1.0));
  estimate.inliers.assign(4, true);
  const ViewPixels pixels(4, Eigen::Vector2d(320.0, 240.0));
  const Result<TargetModelProblem> target = TargetModelProblemInView(
      estimate, CameraIntrinsics{500, 500, 320, 240, 0, 0, 640, 480, 0}, pixels, pixels, std::nullopt);
  ASSERT_FALSE(target.ok());
  EXPECT_EQ(target.error().code, ErrorCode::kScaleRequired);
}

ErrorCode CodeOf(const KnownMotionProblem& problem) {
  const Result<KnownMotionEstimate> estimate = EstimateWithKnownMotion(problem);
  EXPECT_FALSE(estimate.ok());
  return estimate.ok() ? ErrorCode::kDegenerateGeometry : estimate.error().code;
}

TEST(KnownMotionEstimationErrors, InvalidInputsAreNamed) {
  std::uint64_t seed = 300000;
  auto [trial, view] = ProbeAmbiguous(&seed, {6, 0.0, 0.3, 0.0});
  const KnownMotionProblem valid = ProblemOf(trial, {view});
  ASSERT_FALSE(ValidateKnownMotionProblem(valid).has_value());
  KnownMotionProblem problem = valid;
  problem.views[0].R_start_view(0, 0) += 0.1;
  EXPECT_EQ(CodeOf(problem), ErrorCode::kInvalidPosePrior);
  EXPECT_EQ(ValidateKnownMotionProblem(problem)->field, "/views/0/R_start_view");
  problem = valid;
  problem.views[0].sigma.translation_m = 0.0;
  EXPECT_EQ(CodeOf(problem), ErrorCode::kInvalidPosePrior);
  problem = valid;
  problem.views[0].pixels[2] = Eigen::Vector2d(-5.0, 10.0);
  EXPECT_EQ(CodeOf(problem), ErrorCode::kPixelOutOfImage);
  EXPECT_EQ(ValidateKnownMotionProblem(problem)->field, "/views/0/pixels/2");
  problem = valid;
  for (size_t j = 3; j < problem.pixels_desired.size(); ++j) problem.pixels_desired[j].reset();
  EXPECT_EQ(CodeOf(problem), ErrorCode::kTooFewCorrespondences);
  problem = valid;
  problem.hypotheses[0].t_initial_desired.setZero();
  EXPECT_EQ(CodeOf(problem), ErrorCode::kMethodUnsupported);
  problem = valid;
  problem.camera_distance_m = -1.0;
  EXPECT_EQ(CodeOf(problem), ErrorCode::kInvalidScale);
  problem = valid;
  problem.measurement_noise = MeasurementNoise{0.0, 0.0};
  EXPECT_EQ(CodeOf(problem), ErrorCode::kInvalidMeasurementNoise);
}
}  // namespace
}  // namespace vsplan
