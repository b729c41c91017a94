// EstimateFromTwoViews (estimation_steps.h): seeded RANSAC of the essential
// matrix, the homography and the pure rotation on the bearings of both views,
// the decompositions chosen by cheirality, the joint refinement of each
// model, and the model chosen by GRIC on the refined residuals
// (pose_estimation.h describes the pipeline).

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <utility>

#include "essential.h"
#include "estimation_steps.h"
#include "homography.h"
#include "model_selection.h"
#include "rotation_only.h"
#include "two_view_geometry.h"
#include "two_view_refinement.h"

namespace vsplan {

namespace {

// Cheirality: of the inliers with parallax, the chosen decomposition must put
// more than this share in front of both cameras; the rest become outliers
// (a poor linear estimate from weak geometry misplaces some; the refinement
// and the inlier revision that follow take them back).
constexpr double kMinInFrontShare = 0.5;
// Refinement starts beyond the best hypothesis of the chosen model.
constexpr int kMaxExtraStarts = 3;

// ---------------------------------------------------------------- two views

struct ModelFit {
  EstimationMethod method = EstimationMethod::kEssential;
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  // E, H or R
  std::vector<bool> inliers;
  int num_inliers = 0;
  double msac = std::numeric_limits<double>::infinity();  // sum of min(r^2, threshold^2), px^2
  // Other usable hypotheses of the same model, best first: the refinement
  // starts from each and keeps the best (weak geometry has local minima).
  std::vector<ModelFit> runners_up;
};

struct LinearEstimate {
  RelativePose pose;
  std::vector<Eigen::Vector3d> points_initial;
  std::vector<bool> inliers;
  bool ambiguous = false;
  std::optional<RelativePose> alternative;
};

// The linear two-view models are judged with a looser threshold than the
// refined one: on weak geometry (nine points, a narrow target, a few percent
// of focal error) the eight-point residuals of true inliers reach several
// pixels. The refinement then revises the inliers at the strict threshold.
constexpr double kLinearThresholdFactor = 2.5;
double LinearThresholdPx(const EstimationOptions& options) {
  return kLinearThresholdFactor * options.ransac_threshold_px;
}

// RANSAC (with its local least-squares refits), then the hypotheses of
// another solver, if any, compete on the same MSAC score.
template <class Fit, class Residual>
std::optional<ModelFit> FitModel(EstimationMethod method, int sample_size, const std::vector<BearingPair>& pairs,
                                 const Fit& fit, const Residual& residual, const EstimationOptions& options,
                                 const std::vector<Eigen::Matrix3d>& other_hypotheses = {}) {
  const int n = static_cast<int>(pairs.size());
  const double threshold = LinearThresholdPx(options);
  // A fit is only used with at least kMinInlierShare inliers, so draws beyond
  // those that find such a model with the requested confidence are wasted.
  RansacOptions ransac_options = ToRansacOptions(options, threshold);
  ransac_options.max_iterations = std::min(
      ransac_options.max_iterations, RansacIterationsNeeded(kMinInlierShare, sample_size, options.ransac_confidence));
  const auto ransac = Ransac<Eigen::Matrix3d>(n, sample_size, fit, residual, ransac_options, options.deadline);
  if (!ransac) return std::nullopt;
  const auto evaluate = [&](const Eigen::Matrix3d& matrix) {
    ModelFit candidate;
    candidate.method = method;
    candidate.matrix = matrix;
    candidate.inliers.assign(n, false);
    candidate.msac = 0.0;
    for (int i = 0; i < n; ++i) {
      const double r = residual(matrix, i);
      candidate.inliers[i] = r < threshold;
      candidate.num_inliers += candidate.inliers[i] ? 1 : 0;
      candidate.msac += candidate.inliers[i] ? r * r : threshold * threshold;
    }
    return candidate;
  };
  std::vector<ModelFit> ranked = {evaluate(ransac->model)};
  for (const Eigen::Matrix3d& hypothesis : other_hypotheses) ranked.push_back(evaluate(hypothesis));
  std::stable_sort(ranked.begin(), ranked.end(), [](const ModelFit& a, const ModelFit& b) { return a.msac < b.msac; });
  ModelFit best = ranked.front();
  for (size_t k = 1; k < ranked.size() && static_cast<int>(best.runners_up.size()) < kMaxExtraStarts; ++k) {
    const Eigen::Matrix3d& M = ranked[k].matrix;
    const bool distinct = std::min((M / M.norm() - best.matrix / best.matrix.norm()).norm(),
                                   (M / M.norm() + best.matrix / best.matrix.norm()).norm()) > 1e-6;
    if (distinct && ranked[k].num_inliers >= std::max<double>(sample_size, kMinInlierShare * n)) {
      best.runners_up.push_back(ranked[k]);
    }
  }
  return best;
}

struct Conditioning {
  Eigen::Matrix3d initial;
  Eigen::Matrix3d desired;
};

std::optional<ModelFit> FitEssential(const std::vector<BearingPair>& pairs, const Conditioning& c,
                                     const EstimationOptions& options) {
  if (pairs.size() < static_cast<size_t>(kMinCorrespondencesEssential)) return std::nullopt;
  const auto fit = [&](const std::vector<int>& indices) {
    return EightPointEssential(pairs, indices, c.initial, c.desired);
  };
  const auto residual = [&](const Eigen::Matrix3d& E, int i) { return EssentialSampsonErrorPx(E, pairs[i]); };
  std::optional<ModelFit> eight_point =
      FitModel(EstimationMethod::kEssential, kMinCorrespondencesEssential, pairs, fit, residual, options);
  // Weak geometry (some correspondences beyond the threshold or residuals of
  // pixels): OpenCV's five-point hypotheses join the eight-point ones.
  constexpr double kWeakInlierShare = 0.9;
  const int n = static_cast<int>(pairs.size());
  const double rms = eight_point ? std::sqrt(eight_point->msac / n) : HUGE_VAL;
  const bool out_of_time = options.deadline && std::chrono::steady_clock::now() >= *options.deadline;
  if (out_of_time ||
      (eight_point && eight_point->num_inliers >= kWeakInlierShare * n && rms < options.ransac_threshold_px)) {
    return eight_point;
  }
  return FitModel(EstimationMethod::kEssential, kMinCorrespondencesEssential, pairs, fit, residual, options,
                  FivePointEssentialOpenCv(pairs, LinearThresholdPx(options)));
}

std::optional<ModelFit> FitPlane(const std::vector<BearingPair>& pairs, const Conditioning& c,
                                 const EstimationOptions& options) {
  const auto fit = [&](const std::vector<int>& indices) { return DltHomography(pairs, indices, c.initial, c.desired); };
  const auto residual = [&](const Eigen::Matrix3d& H, int i) {
    return HomographyTransferErrorPx(H, H.inverse(), pairs[i]);
  };
  return FitModel(EstimationMethod::kHomography, kMinCorrespondencesPlanar, pairs, fit, residual, options);
}

std::optional<ModelFit> FitPureRotation(const std::vector<BearingPair>& pairs, const EstimationOptions& options) {
  const auto fit = [&](const std::vector<int>& indices) {
    return std::vector<Eigen::Matrix3d>{FitRotation(pairs, indices)};
  };
  const auto residual = [&](const Eigen::Matrix3d& R, int i) { return RotationTransferErrorPx(R, pairs[i]); };
  return FitModel(EstimationMethod::kPureRotation, 2, pairs, fit, residual, options);
}

// Cheirality votes of the inliers under `pose`: a point votes when its rays
// have parallax (the angle between them, in pixels, above
// kMinCheiralityParallaxPx); a point near infinity has a depth sign that
// noise decides, so it abstains and stays an inlier.
struct CheiralityVotes {
  int in_front = 0;
  int behind = 0;
  std::vector<bool> kept;  // inliers that are in front or abstain
};

CheiralityVotes CountInFront(const RelativePose& pose, const std::vector<BearingPair>& pairs,
                             const std::vector<bool>& inliers) {
  constexpr double kMinCheiralityParallaxPx = 4.0;
  CheiralityVotes votes;
  votes.kept.assign(pairs.size(), false);
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (!inliers[i]) continue;
    const Triangulation tri = TriangulateMidpoint(pose, pairs[i]);
    const double parallax_px =
        AngleBetween(pairs[i].initial, pose.R_initial_desired * pairs[i].desired) * pairs[i].pixels_per_radian_initial;
    const bool front = !tri.parallel && tri.depth_initial > 0.0 && tri.depth_desired > 0.0;
    if (parallax_px < kMinCheiralityParallaxPx) {
      votes.kept[i] = true;
    } else if (front) {
      votes.kept[i] = true;
      ++votes.in_front;
    } else {
      ++votes.behind;
    }
  }
  return votes;
}

std::vector<Eigen::Vector3d> TriangulateAll(const RelativePose& pose, const std::vector<BearingPair>& pairs) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(pairs.size());
  for (const BearingPair& pair : pairs) points.push_back(TriangulateMidpoint(pose, pair).point_initial);
  return points;
}

struct Candidate {
  RelativePose pose;
  double preference = 0.0;  // tie-break among candidates with as many points in front
};

// Cheirality (Hartley & Zisserman §9.6.3): keep the candidate with the most
// inliers in front of both cameras; the inliers become those points.
Result<LinearEstimate> ChooseByCheirality(const std::vector<Candidate>& candidates,
                                          const std::vector<BearingPair>& pairs, const ModelFit& fit, int min_points) {
  int best_count = -1;
  int best_behind = 0;
  double best_preference = -std::numeric_limits<double>::infinity();
  LinearEstimate best;
  std::vector<std::pair<int, const Candidate*>> scored;
  for (const Candidate& candidate : candidates) {
    CheiralityVotes votes = CountInFront(candidate.pose, pairs, fit.inliers);
    scored.emplace_back(votes.in_front, &candidate);
    if (votes.in_front > best_count || (votes.in_front == best_count && candidate.preference > best_preference)) {
      best_count = votes.in_front;
      best_behind = votes.behind;
      best_preference = candidate.preference;
      best.pose = candidate.pose;
      best.inliers = std::move(votes.kept);
    }
  }
  const int kept = static_cast<int>(std::count(best.inliers.begin(), best.inliers.end(), true));
  if (best_count <= 0 || best_count <= kMinInFrontShare * (best_count + best_behind) || kept < min_points) {
    return MakeError(ErrorCode::kNoSolutionInFront,
                     "no " + std::string(EstimationMethodName(fit.method)) + " decomposition puts the points in " +
                         "front of both cameras (best: " + std::to_string(std::max(best_count, 0)) + " in front, " +
                         std::to_string(best_behind) + " behind)");
  }
  for (const auto& [count, candidate] : scored) {
    if (count == best_count && (candidate->pose.R_initial_desired - best.pose.R_initial_desired).norm() > 1e-9) {
      best.ambiguous = true;
      best.alternative = candidate->pose;
    }
  }
  best.points_initial = TriangulateAll(best.pose, pairs);
  return best;
}

Result<LinearEstimate> PoseFromEssential(const ModelFit& fit, const std::vector<BearingPair>& pairs) {
  std::vector<Candidate> candidates;
  for (const RelativePose& pose : DecomposeEssential(fit.matrix)) candidates.push_back({pose, 0.0});
  return ChooseByCheirality(candidates, pairs, fit, kMinCorrespondencesEssential);
}

// Of the two decompositions that survive cheirality (Malis–Vargas 2007 §3.3),
// prefer the plane seen more frontally in both views: the mean cosine between
// the normal and the bearings.
double Frontality(const PlanarPose& planar, const std::vector<BearingPair>& pairs) {
  const Eigen::Vector3d normal_initial = planar.pose.R_initial_desired * planar.normal_desired;
  double sum = 0.0;
  for (const BearingPair& pair : pairs) {
    sum += std::abs(planar.normal_desired.dot(pair.desired)) + std::abs(normal_initial.dot(pair.initial));
  }
  return sum;
}

Result<LinearEstimate> PoseFromHomography(const ModelFit& fit, const std::vector<BearingPair>& pairs) {
  std::vector<Candidate> candidates;
  for (const PlanarPose& planar : DecomposeHomography(fit.matrix)) {
    if (planar.pose.t_initial_desired.isZero()) continue;  // a rotation: the rotation model covers it
    candidates.push_back({planar.pose, Frontality(planar, pairs)});
  }
  return ChooseByCheirality(candidates, pairs, fit, kMinCorrespondencesPlanar);
}

LinearEstimate PoseFromRotation(const ModelFit& fit, const std::vector<BearingPair>& pairs) {
  LinearEstimate estimate;
  estimate.pose.R_initial_desired = fit.matrix;
  estimate.inliers = fit.inliers;
  for (const BearingPair& pair : pairs) {
    // The direction seen by both views, averaged: the initial bearing and the
    // desired bearing rotated into the initial frame.
    estimate.points_initial.push_back((pair.initial + fit.matrix * pair.desired).normalized());
  }
  return estimate;
}

int MinInliers(EstimationMethod method) {
  switch (method) {
    case EstimationMethod::kEssential:
      return kMinCorrespondencesEssential;
    case EstimationMethod::kHomography:
      return kMinCorrespondencesPlanar;
    case EstimationMethod::kPnp:
      return kMinCorrespondencesPnp;
    case EstimationMethod::kPureRotation:
      return kMinCorrespondencesPlanar;
  }
  return kMinCorrespondencesEssential;
}

// The fits that may take part: enough inliers for their method, and at
// least kMinInlierShare of the correspondences.
std::vector<ModelFit> UsableFits(const std::vector<std::optional<ModelFit>>& fits) {
  std::vector<ModelFit> usable;
  for (const auto& fit : fits) {
    if (!fit || fit->num_inliers < MinInliers(fit->method) ||
        fit->num_inliers < kMinInlierShare * static_cast<double>(fit->inliers.size())) {
      continue;
    }
    usable.push_back(*fit);
  }
  return usable;
}

Result<LinearEstimate> LinearFromFit(const ModelFit& fit, const std::vector<BearingPair>& pairs) {
  switch (fit.method) {
    case EstimationMethod::kEssential:
      return PoseFromEssential(fit, pairs);
    case EstimationMethod::kHomography:
      return PoseFromHomography(fit, pairs);
    case EstimationMethod::kPureRotation:
      return PoseFromRotation(fit, pairs);
    case EstimationMethod::kPnp:
      break;
  }
  return MakeError(ErrorCode::kDegenerateGeometry, "no two-view model applies");
}

// Fewer than 8 correspondences: only a plane or a rotation can be fitted, and
// every point must agree with it within the linear threshold (a non-planar
// scene leaves tens of pixels of parallax).
bool ExplainsAll(const std::vector<ModelFit>& fits, const std::vector<BearingPair>& pairs,
                 const EstimationOptions& options) {
  for (const ModelFit& fit : fits) {
    const Eigen::Matrix3d& M = fit.matrix;
    const Eigen::Matrix3d M_inverse = M.inverse();
    bool all = fit.method != EstimationMethod::kEssential;
    for (size_t i = 0; i < pairs.size() && all; ++i) {
      const double residual = fit.method == EstimationMethod::kHomography
                                  ? HomographyTransferErrorPx(M, M_inverse, pairs[i])
                                  : RotationTransferErrorPx(M, pairs[i]);
      all = residual < LinearThresholdPx(options);
    }
    if (all) return true;
  }
  return false;
}

std::vector<BearingPair> BackProjectAll(const UnifiedCamera& camera, const EstimationProblem& problem) {
  std::vector<BearingPair> pairs;
  pairs.reserve(problem.pixels_initial.size());
  for (size_t i = 0; i < problem.pixels_initial.size(); ++i) {
    BearingPair pair;
    pair.initial = *camera.BackProject(problem.pixels_initial[i]);
    pair.desired = *camera.BackProject(problem.pixels_desired[i]);
    pair.pixels_per_radian_initial = camera.PixelsPerRadian(pair.initial);
    pair.pixels_per_radian_desired = camera.PixelsPerRadian(pair.desired);
    pairs.push_back(pair);
  }
  return pairs;
}

// Inliers after refinement: the points whose pixel residual in both views,
// RMS over the four coordinates, is below the RANSAC threshold.
std::vector<bool> ReclassifyInliers(const UnifiedCamera& camera, const EstimationProblem& problem,
                                    const TwoViewState& state, double threshold_px) {
  std::vector<bool> inliers(problem.pixels_initial.size());
  for (size_t i = 0; i < inliers.size(); ++i) {
    const Eigen::Vector4d r =
        TwoViewResidual(camera, state.R_initial_desired, state.t_initial_desired, state.points_initial[i],
                        problem.pixels_initial[i], problem.pixels_desired[i]);
    inliers[i] = r.allFinite() && r.norm() / std::sqrt(2.0) < threshold_px;
  }
  return inliers;
}

// Joint refinement (Shen–Chesi (19), in pixels), then the inlier set is
// revised with the refined model and the refinement repeated while it
// changes: a poor linear estimate from weak geometry rejects good points,
// which the refined model takes back. Returns the total LM iterations.
int RefineAndReclassify(const UnifiedCamera& camera, const EstimationProblem& problem,
                        const std::vector<BearingPair>& pairs, TranslationModel model, const EstimationOptions& options,
                        TwoViewState* state, std::vector<bool>* inliers) {
  constexpr int kMaxRounds = 3;
  const bool has_depth = model != TranslationModel::kZero;
  int iterations = 0;
  for (int round = 0; round < kMaxRounds; ++round) {
    const TwoViewObservations observations{&camera, &problem.pixels_initial, &problem.pixels_desired,
                                           InlierIndices(*inliers)};
    iterations +=
        RefineTwoView(observations, model, options.refinement_max_iterations, state, options.deadline).iterations;
    const RelativePose refined{state->R_initial_desired, state->t_initial_desired};
    for (size_t i = 0; i < pairs.size() && has_depth; ++i) {
      if (!(*inliers)[i]) state->points_initial[i] = TriangulateMidpoint(refined, pairs[i]).point_initial;
    }
    std::vector<bool> updated = ReclassifyInliers(camera, problem, *state, options.ransac_threshold_px);
    const int count = static_cast<int>(std::count(updated.begin(), updated.end(), true));
    if (updated == *inliers || count < kMinCorrespondencesPlanar) break;
    *inliers = std::move(updated);
  }
  return iterations;
}

// One fitted model carried through: linear pose, refinement, and its GRIC on
// the final pixel residuals.
struct TwoViewCandidate {
  ModelFit fit;
  LinearEstimate linear;
  TwoViewState state;
  std::vector<bool> inliers;
  int refinement_iterations = 0;
  TwoViewState start;                // the linear estimate the refinement started from
  std::vector<double> residuals_px;  // per correspondence: the 4-D reprojection residual norm
  double msac = 0.0;                 // sum of min(r^2, threshold^2) over all correspondences, px^2
};

GricModel GricModelOf(EstimationMethod method) {
  switch (method) {
    case EstimationMethod::kPureRotation:
      return kGricRotation;
    case EstimationMethod::kHomography:
      return kGricHomography;
    default:
      return kGricEssential;
  }
}

TranslationModel RefinementModel(EstimationMethod method) {
  switch (method) {
    case EstimationMethod::kPureRotation:
      return TranslationModel::kZero;
    case EstimationMethod::kHomography:
      return TranslationModel::kPlanar;
    default:
      return TranslationModel::kUnitNorm;
  }
}

// The plane w^T p = 1 (initial frame) nearest to the inlier points in least
// squares. Precondition: the plane does not pass through the initial camera
// centre (it is seen, so it does not).
Eigen::Vector3d FitPlaneThroughOrigin(const std::vector<Eigen::Vector3d>& points, const std::vector<bool>& inliers) {
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    if (!inliers[i]) continue;
    normal += points[i] * points[i].transpose();
    rhs += points[i];
  }
  return normal.ldlt().solve(rhs);
}

TwoViewCandidate RefineFrom(const UnifiedCamera& camera, const EstimationProblem& problem,
                            const std::vector<BearingPair>& pairs, const ModelFit& fit, const LinearEstimate& linear,
                            const EstimationOptions& options) {
  TwoViewCandidate candidate;
  candidate.fit = fit;
  candidate.linear = linear;
  candidate.inliers = linear.inliers;
  candidate.state = {linear.pose.R_initial_desired, linear.pose.t_initial_desired, linear.points_initial};
  const TranslationModel model = RefinementModel(fit.method);
  if (model == TranslationModel::kPlanar) {
    candidate.state.plane_initial = FitPlaneThroughOrigin(candidate.state.points_initial, candidate.inliers);
    for (size_t i = 0; i < pairs.size(); ++i) {
      if (candidate.inliers[i])
        candidate.state.points_initial[i] = pairs[i].initial / candidate.state.plane_initial.dot(pairs[i].initial);
    }
  }
  candidate.start = candidate.state;
  if (options.refine) {
    candidate.refinement_iterations =
        RefineAndReclassify(camera, problem, pairs, model, options, &candidate.state, &candidate.inliers);
  }
  // The reprojection residuals are the distances to the fitted model in the
  // joint image space, what GRIC weighs.
  candidate.residuals_px.resize(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    candidate.residuals_px[i] =
        TwoViewResidual(camera, candidate.state.R_initial_desired, candidate.state.t_initial_desired,
                        candidate.state.points_initial[i], problem.pixels_initial[i], problem.pixels_desired[i])
            .norm();
  }
  const double threshold_squared = options.ransac_threshold_px * options.ransac_threshold_px;
  for (double r : candidate.residuals_px) candidate.msac += std::min(r * r, threshold_squared);
  return candidate;
}

// The linear starts of a fit: each usable hypothesis decomposed by
// cheirality, and for a plane both decompositions that survive it.
std::vector<LinearEstimate> LinearStarts(const ModelFit& fit, const std::vector<BearingPair>& pairs,
                                         std::optional<Error>* first_error) {
  std::vector<ModelFit> hypotheses = {fit};
  hypotheses.insert(hypotheses.end(), fit.runners_up.begin(), fit.runners_up.end());
  std::vector<LinearEstimate> starts;
  for (const ModelFit& hypothesis : hypotheses) {
    Result<LinearEstimate> linear = LinearFromFit(hypothesis, pairs);
    if (!linear) {
      if (!*first_error) *first_error = linear.error();
      continue;
    }
    starts.push_back(*linear);
    if (!linear->alternative) continue;
    LinearEstimate other = *linear;
    other.pose = *linear->alternative;
    other.alternative = linear->pose;
    other.inliers = CountInFront(other.pose, pairs, hypothesis.inliers).kept;
    other.points_initial = TriangulateAll(other.pose, pairs);
    starts.push_back(std::move(other));
  }
  return starts;
}

// Refines every start and keeps the lowest MSAC cost; for a plane the other
// refined decomposition becomes the reported alternative.
Result<TwoViewCandidate> BuildCandidate(const UnifiedCamera& camera, const EstimationProblem& problem,
                                        const std::vector<BearingPair>& pairs, const ModelFit& fit,
                                        const EstimationOptions& options) {
  std::optional<Error> first_error;
  const std::vector<LinearEstimate> starts = LinearStarts(fit, pairs, &first_error);
  if (starts.empty()) return *first_error;
  std::vector<TwoViewCandidate> refined;
  for (const LinearEstimate& start : starts) refined.push_back(RefineFrom(camera, problem, pairs, fit, start, options));
  size_t best = 0;
  for (size_t k = 1; k < refined.size(); ++k) {
    if (refined[k].msac < refined[best].msac) best = k;
  }
  TwoViewCandidate chosen = std::move(refined[best]);
  if (chosen.linear.alternative) {
    for (size_t k = 0; k < refined.size(); ++k) {
      const bool is_other =
          k != best &&
          (refined[k].linear.pose.R_initial_desired - chosen.linear.alternative->R_initial_desired).norm() < 1e-12;
      if (is_other)
        chosen.linear.alternative =
            RelativePose{refined[k].state.R_initial_desired, refined[k].state.t_initial_desired};
    }
  }
  return chosen;
}

// The pixel noise for GRIC between structure and rotation, estimated from the
// refined structure (the most general model, Torr 1998 §4): its inlier
// residuals have 4n - (5 + 3n) = n - 5 degrees of freedom. With too few
// points to estimate it, the noise the options assume.
double NoiseSigmaPx(const TwoViewCandidate& structure, const EstimationOptions& options) {
  constexpr int kMinPointsForNoiseEstimate = 8;
  constexpr double kMinSigmaPx = 0.01;  // noise-free data: keep the criterion finite
  double sum_squared = 0.0;
  int n = 0;
  for (size_t i = 0; i < structure.inliers.size(); ++i) {
    if (!structure.inliers[i]) continue;
    sum_squared += structure.residuals_px[i] * structure.residuals_px[i];
    ++n;
  }
  if (n < kMinPointsForNoiseEstimate) return options.expected_noise_px;
  return std::max(std::sqrt(sum_squared / (n - 5)), kMinSigmaPx);
}

RelativePoseEstimate ToEstimate(const UnifiedCamera& camera, const EstimationProblem& problem,
                                TwoViewCandidate candidate) {
  RelativePoseEstimate estimate;
  estimate.method = candidate.fit.method;
  estimate.has_depth = candidate.fit.method != EstimationMethod::kPureRotation;
  estimate.ambiguous = candidate.linear.ambiguous;
  if (candidate.linear.alternative) {
    estimate.alternative_R_initial_desired = candidate.linear.alternative->R_initial_desired;
    estimate.alternative_t_initial_desired = candidate.linear.alternative->t_initial_desired;
  }
  estimate.refinement_iterations = candidate.refinement_iterations;
  FillInliers(candidate.inliers, &estimate);
  const std::vector<int> indices = InlierIndices(candidate.inliers);
  const TwoViewState& start = candidate.start;
  const Rms linear_rms =
      ReprojectionRms(camera, problem, start.R_initial_desired, start.t_initial_desired, start.points_initial, indices);
  estimate.linear_rms_initial_px = linear_rms.initial;
  estimate.linear_rms_desired_px = linear_rms.desired;
  TwoViewState& state = candidate.state;
  const Rms rms =
      ReprojectionRms(camera, problem, state.R_initial_desired, state.t_initial_desired, state.points_initial, indices);
  estimate.rms_initial_px = rms.initial;
  estimate.rms_desired_px = rms.desired;
  estimate.R_initial_desired = state.R_initial_desired;
  estimate.t_initial_desired = state.t_initial_desired;
  estimate.points_initial = std::move(state.points_initial);
  if (problem.camera_distance_m && estimate.has_depth) {
    // Shen–Chesi (44): the estimated distance alpha between the camera centres fixes the scale.
    const double scale = *problem.camera_distance_m / estimate.t_initial_desired.norm();
    estimate.t_initial_desired *= scale;
    for (Eigen::Vector3d& p : estimate.points_initial) p *= scale;
    estimate.metric = true;
  }
  return estimate;
}

// Model selection: RANSAC fits of the essential matrix, the homography and
// the pure rotation, then the choice below. Comparing after refinement
// matters: on weak geometry (nine points, a narrow target) the linear
// eight-point residuals are pixels, the refined ones the noise.
}  // namespace

Result<RelativePoseEstimate> EstimateFromTwoViews(const UnifiedCamera& camera, const EstimationProblem& problem,
                                                  const EstimationOptions& options) {
  const std::vector<BearingPair> pairs = BackProjectAll(camera, problem);
  std::vector<Eigen::Vector3d> bearings_initial, bearings_desired;
  for (const BearingPair& pair : pairs) {
    bearings_initial.push_back(pair.initial);
    bearings_desired.push_back(pair.desired);
  }
  const Conditioning conditioning{VirtualPlaneConditioning(bearings_initial),
                                  VirtualPlaneConditioning(bearings_desired)};
  const std::vector<ModelFit> fits =
      UsableFits({FitEssential(pairs, conditioning, options), FitPlane(pairs, conditioning, options),
                  FitPureRotation(pairs, options)});
  const int n = static_cast<int>(pairs.size());
  if (n < kMinCorrespondencesEssential && !ExplainsAll(fits, pairs, options)) {
    return MakeError(ErrorCode::kTooFewCorrespondences,
                     std::to_string(n) +
                         " correspondences are not all explained by a plane or a pure rotation; a "
                         "general scene needs at least " +
                         std::to_string(kMinCorrespondencesEssential));
  }
  if (fits.empty()) {
    return MakeError(ErrorCode::kTooFewInliers,
                     "no model (essential: 8, homography: 4, rotation: 4) kept enough inliers among " +
                         std::to_string(n) + " correspondences");
  }
  // Every usable model is refined (Torr's GRIC wants maximum-likelihood
  // residuals: the linear eight-point ones on weak geometry are pixels where
  // the refined ones are the noise), then GRIC chooses among the general
  // structure (d = 3, k = 5), the plane (d = 2, k = 8; a plane is a critical
  // surface of the general model) and the pure rotation (d = 2, k = 3), with
  // the noise estimated from the refined general structure.
  std::vector<TwoViewCandidate> candidates;
  std::optional<Error> first_error;
  const TwoViewCandidate* general = nullptr;
  for (const ModelFit& fit : fits) {
    Result<TwoViewCandidate> candidate = BuildCandidate(camera, problem, pairs, fit, options);
    if (!candidate) {
      if (!first_error) first_error = candidate.error();
      continue;
    }
    candidates.push_back(std::move(candidate.value()));
  }
  if (candidates.empty()) return *first_error;
  for (const TwoViewCandidate& candidate : candidates) {
    if (candidate.fit.method == EstimationMethod::kEssential) general = &candidate;
  }
  const double sigma = general ? NoiseSigmaPx(*general, options) : options.expected_noise_px;
  size_t best = 0;
  double best_gric = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < candidates.size(); ++k) {
    const double gric = Gric(candidates[k].residuals_px, sigma, GricModelOf(candidates[k].fit.method));
    if (gric < best_gric) {
      best_gric = gric;
      best = k;
    }
  }
  return ToEstimate(camera, problem, std::move(candidates[best]));
}

}  // namespace vsplan
