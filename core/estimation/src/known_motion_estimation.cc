// EstimateWithKnownMotion (known_motion_estimation.h): steps 3-5, every start
// (known_motion_steps.h) refined on all the views with its inliers revised
// (multi_view_refinement.h), the minima compared, and the estimate
// assembled.

#include "vsplan/core/estimation/known_motion_estimation.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "estimation_steps.h"
#include "known_motion_steps.h"
#include "pose_uncertainty.h"
#include "vsplan/core/geometry/rotation.h"

namespace vsplan {

namespace {

using Candidate = KnownMotionCandidate;
using Context = KnownMotionContext;

constexpr double kRadiansPerDegree = M_PI / 180.0;

std::vector<int> IndicesOf(const std::vector<bool>& flags) { return InlierIndices(flags); }

MultiViewObservations FitOf(const Context& context, const Candidate& candidate,
                            const std::vector<double>* weights = nullptr) {
  MultiViewObservations observations = context.observations;
  observations.planar = candidate.planar;
  observations.indices = IndicesOf(candidate.inliers);
  observations.weights = weights;
  return observations;
}

void Refine(const Context& context, Candidate* candidate, const std::vector<double>* weights, int max_iterations) {
  candidate->iterations +=
      RefineMultiView(FitOf(context, *candidate, weights), max_iterations, &candidate->state, context.options.deadline)
          .iterations;
}

// Cauchy weights at half the test's radius of each correspondence, from the
// candidate's state (as the two-view estimator's robust refinement).
void RefineRobustly(const Context& context, Candidate* candidate) {
  std::vector<double> weights(context.judgeable.size(), 1.0);
  for (int round = 0; round < kRobustRounds; ++round) {
    for (int j : IndicesOf(candidate->inliers)) {
      const Eigen::VectorXd r = FeatureResidual(context.observations, candidate->state, j);
      const double scale_px = 0.5 * std::sqrt(context.thresholds[j]) * context.noise.pixel_sigma_px;
      weights[j] = CauchyWeight(r.allFinite() ? r.squaredNorm() : HUGE_VAL, scale_px);
    }
    Refine(context, candidate, &weights, kRobustIterations);
  }
}

// The candidate's residuals against the chi-square test (the points of
// correspondences outside the fit refined alone first) and its costs.
void Judge(const Context& context, Candidate* candidate) {
  std::vector<int> outside;
  for (size_t j = 0; j < context.judgeable.size(); ++j) {
    if (context.judgeable[j] && !candidate->inliers[j]) outside.push_back(static_cast<int>(j));
  }
  const MultiViewObservations fit = FitOf(context, *candidate);
  RefinePointsAlone(fit, outside, &candidate->state);
  candidate->analysis = AnalyzeMultiView(fit, candidate->state);
  JointCostAccumulator joint(context.noise);
  double rejected_cost = 0.0;
  candidate->normalized.assign(context.judgeable.size(), HUGE_VAL);
  for (size_t j = 0; j < context.judgeable.size(); ++j) {
    if (!context.judgeable[j]) continue;
    const Eigen::VectorXd r = FeatureResidual(context.observations, candidate->state, static_cast<int>(j));
    const FeatureSensitivity sensitivity = candidate->analysis.valid
                                               ? candidate->analysis.residual_sensitivity[j]
                                               : FeatureSensitivity::Zero(r.size(), kIntrinsicParameterCount);
    candidate->normalized[j] = NormalizedResidual(r, sensitivity, context.noise);
    if (candidate->inliers[j]) {
      joint.Add(r, sensitivity);
    } else {
      rejected_cost += context.thresholds[j];
    }
  }
  candidate->prior_cost =
      ViewPriorCost(fit, candidate->state) / (context.noise.pixel_sigma_px * context.noise.pixel_sigma_px);
  candidate->fit_cost = candidate->analysis.valid ? joint.Cost() + candidate->prior_cost : HUGE_VAL;
  candidate->data_cost = candidate->analysis.valid ? joint.Cost() + rejected_cost : HUGE_VAL;
}

std::vector<bool> PassTheTest(const Context& context, const Candidate& candidate) {
  std::vector<bool> pass(context.judgeable.size(), false);
  for (size_t j = 0; j < pass.size(); ++j) {
    pass[j] = context.judgeable[j] && candidate.normalized[j] <= context.thresholds[j];
  }
  return pass;
}

// The start and the desired view each keep a planar view's worth.
bool EnoughInliers(const Context& context, const std::vector<bool>& inliers) {
  int start = 0, desired = 0;
  for (size_t j = 0; j < inliers.size(); ++j) {
    if (!inliers[j]) continue;
    start += context.problem.pixels_start[j] ? 1 : 0;
    desired += context.problem.pixels_desired[j] ? 1 : 0;
  }
  return start >= kMinCorrespondencesPlanar && desired >= kMinCorrespondencesPlanar;
}

bool Usable(const Context& context, const std::optional<Candidate>& candidate) {
  return candidate && EnoughInliers(context, candidate->inliers) && std::isfinite(candidate->data_cost);
}

// Step 3 for one start: the robust refinement, then the inliers revised by
// the test and the refinement repeated while they change.
std::optional<Candidate> Refined(const Context& context, std::optional<Candidate> candidate) {
  if (!candidate) return std::nullopt;
  if (context.options.refine) RefineRobustly(context, &*candidate);
  Judge(context, &*candidate);
  if (!context.options.refine) return candidate;
  std::vector<bool> pass = PassTheTest(context, *candidate);
  for (int round = 0; round <= kMaxInlierRounds && EnoughInliers(context, pass); ++round) {
    candidate->inliers = std::move(pass);
    Refine(context, &*candidate, nullptr, context.options.refinement_max_iterations);
    Judge(context, &*candidate);
    pass = PassTheTest(context, *candidate);
    if (pass == candidate->inliers) break;
  }
  return candidate;
}

std::optional<KnownMotionUncertainty> UncertaintyOf(const Context& context, const Candidate& candidate) {
  return MultiViewUncertainty(candidate.analysis, kDesiredView, context.observations.views[kDesiredView].freedom,
                              candidate.state.poses[kDesiredView].t_start_view, HypothesisUnit(context, candidate),
                              context.noise);
}

double RotationBetweenDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return LogSO3(a.transpose() * b).norm() / kRadiansPerDegree;
}

// Two refined starts that ended at one minimum: their desired rotations
// within kSameMinimumSigmas of the better one's 1-sigma (never less than
// kMinDistinctDeg), and their translations within its 1-sigma (never less
// than kMinDistinctDeg of arc at the camera distance), as the two-view
// estimator's SameMinimum.
bool SameMinimum(const Context& context, const Candidate& better, const Candidate& other) {
  const std::optional<KnownMotionUncertainty> uncertainty = UncertaintyOf(context, better);
  const ViewPose& a = better.state.poses[kDesiredView];
  const ViewPose& b = other.state.poses[kDesiredView];
  const double rotation_sigma_deg = uncertainty ? uncertainty->rotation_deg : 0.0;
  const double translation_sigma = uncertainty ? uncertainty->translation_m : 0.0;
  const double min_translation = kMinDistinctDeg * kRadiansPerDegree * a.t_start_view.norm();
  return RotationBetweenDeg(a.R_start_view, b.R_start_view) <=
             std::max(kMinDistinctDeg, kSameMinimumSigmas * rotation_sigma_deg) &&
         (a.t_start_view - b.t_start_view).norm() <= std::max(min_translation, kSameMinimumSigmas * translation_sigma);
}

// The residual degrees of freedom of a fit: two per observation of an
// inlier, less its point's parameters, the plane's and the desired pose's
// (a known view's six parameters and its prior's six residuals cancel; for
// a translating target its prior has three, the rotation's).
int ResidualDof(const Context& context, const Candidate& candidate) {
  const int free_translations =
      context.problem.target_translates ? 3 * static_cast<int>(context.problem.views.size()) : 0;
  int dof = -PoseParameterCount(context.observations.views[kDesiredView].freedom) - (candidate.planar ? 3 : 0) -
            free_translations;
  for (int j : IndicesOf(candidate.inliers)) {
    dof += 2 * static_cast<int>(ViewsSeeing(context.observations, j).size()) - (candidate.planar ? 2 : 3);
  }
  return dof;
}

double RmsPx(const Context& context, const Candidate& candidate) {
  double sum = 0.0;
  int count = 0;
  for (int j : IndicesOf(candidate.inliers)) {
    const Eigen::VectorXd r = FeatureResidual(context.observations, candidate.state, j);
    sum += r.squaredNorm();
    count += static_cast<int>(r.size() / 2);
  }
  return count > 0 ? std::sqrt(sum / count) : 0.0;
}

KnownMotionHypothesis Report(const Context& context, const Candidate& candidate) {
  const ViewPose& desired = candidate.state.poses[kDesiredView];
  KnownMotionHypothesis reported;
  reported.refined = {desired.R_start_view, desired.t_start_view,      candidate.Cost(),
                      candidate.prior_cost, RmsPx(context, candidate), candidate.state.points_start};
  if (candidate.planar) {
    reported.refined.plane_initial = LeastSquaresPlane(candidate.state.points_start, IndicesOf(candidate.inliers));
  }
  reported.inliers = candidate.inliers;
  reported.num_inliers = static_cast<int>(IndicesOf(candidate.inliers).size());
  reported.metres_per_unit = desired.t_start_view.norm() / HypothesisUnit(context, candidate);
  if (candidate.hypothesis != kFromKnownViews) reported.from_hypothesis = candidate.hypothesis;
  return reported;
}

// A hypothesis that could not be started or kept too few inliers: as given,
// at an infinite cost.
KnownMotionHypothesis Unusable(const PoseHypothesis& hypothesis, int h, size_t n) {
  KnownMotionHypothesis reported;
  reported.refined = hypothesis;
  reported.refined.cost = HUGE_VAL;
  reported.refined.prior_cost = 0.0;
  reported.inliers.assign(n, false);
  reported.from_hypothesis = h;
  return reported;
}

std::vector<KnownViewEstimate> ReportedViews(const KnownMotionProblem& problem) {
  std::vector<KnownViewEstimate> views;
  for (const KnownMotionView& view : problem.views) {
    const int measured = static_cast<int>(
        std::count_if(view.pixels.begin(), view.pixels.end(), [](const auto& pixel) { return pixel.has_value(); }));
    views.push_back({view.R_start_view, view.t_start_view_m, measured, Eigen::Vector3d::Zero(), std::nullopt});
  }
  return views;
}

// Step 1's verdict on the known motion: only views that measure
// kMinKnownViewFeatures correspondences count.
std::pair<KnownMotionDegeneracy, std::string> DegeneracyOf(const KnownMotionProblem& problem) {
  const std::vector<KnownViewEstimate> measured = ReportedViews(problem);
  bool counted = false, baseline = false;
  for (size_t k = 0; k < problem.views.size(); ++k) {
    if (measured[k].features_measured < kMinKnownViewFeatures) continue;
    counted = true;
    const KnownMotionView& view = problem.views[k];
    // A translating target: the camera's baseline relative to it is not
    // what the kinematics report; the fit shows what the views separate.
    baseline = baseline || problem.target_translates ||
               view.t_start_view_m.norm() > kMinBaselineSigmas * TranslationSigmaM(view);
  }
  if (!counted) {
    return {KnownMotionDegeneracy::kTooFewFeatures,
            "no view of known motion measures " + std::to_string(kMinKnownViewFeatures) +
                " correspondences: it can neither check the hypotheses' structure nor fix the scale"};
  }
  if (!baseline) {
    return {KnownMotionDegeneracy::kNoBaseline,
            "the known motion is a pure rotation (no view's translation exceeds " +
                std::to_string(static_cast<int>(kMinBaselineSigmas)) +
                " sigma of its kinematics): a rotation shows no parallax, so it fixes no scale and every planar "
                "hypothesis predicts the same image"};
  }
  return {KnownMotionDegeneracy::kNone, ""};
}

// The chosen one's fields of the estimate from its reported hypothesis.
void TakeChosen(KnownMotionEstimate* estimate) {
  const KnownMotionHypothesis& chosen = estimate->hypotheses[estimate->chosen];
  estimate->R_start_desired = chosen.refined.R_initial_desired;
  estimate->t_start_desired = chosen.refined.t_initial_desired;
  estimate->points_start = chosen.refined.points_initial;
  estimate->inliers = chosen.inliers;
  estimate->num_inliers = chosen.num_inliers;
  estimate->metres_per_unit = chosen.metres_per_unit;
  estimate->rms_px = chosen.refined.rms_px;
}

// The hypotheses as given (scaled by a known distance), their inliers the
// correspondences measured in two views or more, the lowest cost chosen.
KnownMotionEstimate Unrefined(const Context& context, KnownMotionDegeneracy degeneracy, std::string reason) {
  const KnownMotionProblem& problem = context.problem;
  KnownMotionEstimate estimate;
  estimate.degeneracy = degeneracy;
  estimate.reason = std::move(reason);
  estimate.metric = problem.camera_distance_m.has_value();
  estimate.target_translates = problem.target_translates;
  for (size_t h = 0; h < problem.hypotheses.size(); ++h) {
    KnownMotionHypothesis reported;
    reported.refined = problem.hypotheses[h];
    reported.inliers = context.judgeable;
    reported.num_inliers = static_cast<int>(IndicesOf(context.judgeable).size());
    reported.from_hypothesis = static_cast<int>(h);
    if (problem.camera_distance_m) {
      const double scale = *problem.camera_distance_m / reported.refined.t_initial_desired.norm();
      ScaleHypothesis(scale, &reported.refined);
      reported.metres_per_unit = scale;
    }
    estimate.hypotheses.push_back(std::move(reported));
    if (problem.hypotheses[h].cost < problem.hypotheses[estimate.chosen].cost) estimate.chosen = static_cast<int>(h);
  }
  estimate.separated = problem.hypotheses.size() == 1;
  TakeChosen(&estimate);
  estimate.views = ReportedViews(problem);
  return estimate;
}

// How far a refined candidate ended from where `start` started (deg); a
// start from the known views is farthest from everything.
double DistanceFromStartDeg(const Context& context, const Candidate& minimum, const Candidate& start) {
  if (start.hypothesis == kFromKnownViews) return HUGE_VAL;
  return RotationBetweenDeg(context.problem.hypotheses[start.hypothesis].R_initial_desired,
                            minimum.state.poses[kDesiredView].R_start_view);
}

// The refined starts grouped by the minimum they reached, best first; in
// each group, the start nearest it first (it stands for the minimum).
std::vector<std::vector<const Candidate*>> GroupByMinimum(const Context& context,
                                                          const std::vector<const Candidate*>& order) {
  std::vector<std::vector<const Candidate*>> groups;
  for (const Candidate* candidate : order) {
    const auto met = std::find_if(groups.begin(), groups.end(), [&](const std::vector<const Candidate*>& group) {
      return SameMinimum(context, *group.front(), *candidate);
    });
    if (met == groups.end()) {
      groups.push_back({candidate});
    } else {
      met->push_back(candidate);
    }
  }
  for (std::vector<const Candidate*>& group : groups) {
    const Candidate& minimum = *group.front();
    std::stable_sort(group.begin(), group.end(), [&](const Candidate* a, const Candidate* b) {
      return DistanceFromStartDeg(context, minimum, *a) < DistanceFromStartDeg(context, minimum, *b);
    });
  }
  return groups;
}

bool Fits(const Context& context, const Candidate& minimum) {
  const int dof = ResidualDof(context, minimum);
  return dof <= 0 || minimum.fit_cost <= ChiSquareQuantile(dof, kKnownMotionFitTailProbability);
}

// The reason the views do not separate the chosen minimum from the others,
// or an empty string when they do (step 4).
std::string NotSeparated(const Context& context, const std::vector<const Candidate*>& minima, int chosen,
                         const std::vector<int>& index) {
  const Candidate& best = *minima.front();
  const int dof = ResidualDof(context, best);
  if (!Fits(context, best)) {
    return "the best minimum does not fit the views (cost " + std::to_string(best.fit_cost) + " for " +
           std::to_string(dof) +
           " degrees of freedom): the declared noise, calibration or kinematics do not hold, or outliers remain";
  }
  const double threshold = 2.0 * std::log(kAmbiguityLikelihoodRatio);
  for (size_t k = 1; k < minima.size(); ++k) {
    const double margin = minima[k]->Cost() - best.Cost();
    if (margin > threshold) continue;
    return "hypothesis " + std::to_string(index[k]) + " fits the views about as well as " + std::to_string(chosen) +
           " (cost difference " + std::to_string(margin) + ", below 2 ln " +
           std::to_string(static_cast<int>(kAmbiguityLikelihoodRatio)) + "): the views do not separate them";
  }
  return "";
}

// A translating target's offset at known view k: the reported translation
// less the refined one, with the sigma of both (each per component; the
// RMS over the three is sqrt(3) sigma).
KnownViewEstimate WithTargetOffset(const Context& context, const Candidate& chosen, size_t k, KnownViewEstimate view) {
  const KnownMotionView& reported = context.problem.views[k];
  view.target_offset_m = reported.t_start_view_m - view.t_start_view_m;
  const std::optional<KnownMotionUncertainty> refined =
      MultiViewUncertainty(chosen.analysis, kFirstKnownView + static_cast<int>(k), PoseFreedom::kFree,
                           view.t_start_view_m, HypothesisUnit(context, chosen), context.noise);
  if (refined) {
    view.target_offset_sigma_m =
        std::hypot(refined->translation_with_calibration_m, std::sqrt(3.0) * TranslationSigmaM(reported));
  }
  return view;
}

KnownMotionEstimate Assemble(const Context& context, const std::vector<std::optional<Candidate>>& candidates) {
  const KnownMotionProblem& problem = context.problem;
  const int given = static_cast<int>(problem.hypotheses.size());
  KnownMotionEstimate estimate;
  estimate.metric = true;
  estimate.target_translates = problem.target_translates;
  std::vector<const Candidate*> order;
  for (int h = 0; h < given; ++h) {
    estimate.hypotheses.push_back(Usable(context, candidates[h])
                                      ? Report(context, *candidates[h])
                                      : Unusable(problem.hypotheses[h], h, context.judgeable.size()));
  }
  for (const std::optional<Candidate>& candidate : candidates) {
    if (Usable(context, candidate)) order.push_back(&*candidate);
  }
  const auto resolved = [](const Candidate* candidate) { return std::floor(candidate->Cost() / kCostResolution); };
  std::stable_sort(order.begin(), order.end(),
                   [&](const Candidate* a, const Candidate* b) { return resolved(a) < resolved(b); });
  // Each minimum stands as the hypothesis nearest it, or as a minimum of its
  // own when only the known views' start reached it.
  std::vector<const Candidate*> minima;
  std::vector<int> index;
  for (const std::vector<const Candidate*>& group : GroupByMinimum(context, order)) {
    const Candidate& standing = *group.front();
    int at = standing.hypothesis;
    if (at == kFromKnownViews) {
      at = static_cast<int>(estimate.hypotheses.size());
      estimate.hypotheses.push_back(Report(context, standing));
    }
    for (const Candidate* member : group) {
      if (member != &standing && member->hypothesis != kFromKnownViews) {
        estimate.hypotheses[member->hypothesis].same_minimum_as = at;
      }
    }
    minima.push_back(&standing);
    index.push_back(at);
  }
  estimate.chosen = index.front();
  estimate.reason = NotSeparated(context, minima, estimate.chosen, index);
  estimate.separated = estimate.reason.empty();
  estimate.fits = Fits(context, *minima.front());
  const Candidate& chosen = *minima.front();
  TakeChosen(&estimate);
  for (size_t j = 0; j < chosen.inliers.size(); ++j) {
    if (context.judgeable[j] && !chosen.inliers[j]) estimate.rejected.push_back(static_cast<int>(j));
  }
  estimate.refinement_iterations = chosen.iterations;
  estimate.views = ReportedViews(problem);
  for (size_t k = 0; k < estimate.views.size(); ++k) {
    estimate.views[k].R_start_view = chosen.state.poses[kFirstKnownView + k].R_start_view;
    estimate.views[k].t_start_view_m = chosen.state.poses[kFirstKnownView + k].t_start_view;
    if (problem.target_translates) estimate.views[k] = WithTargetOffset(context, chosen, k, estimate.views[k]);
  }
  estimate.uncertainty = UncertaintyOf(context, chosen);
  return estimate;
}

}  // namespace

ViewPixels MeasuredPixels(const std::vector<Eigen::Vector2d>& pixels) { return {pixels.begin(), pixels.end()}; }

const char* KnownMotionDegeneracyName(KnownMotionDegeneracy degeneracy) {
  switch (degeneracy) {
    case KnownMotionDegeneracy::kNone:
      return "none";
    case KnownMotionDegeneracy::kNoBaseline:
      return "no_baseline";
    case KnownMotionDegeneracy::kTooFewFeatures:
      return "too_few_features";
  }
  return "unknown";
}

Result<KnownMotionEstimate> EstimateWithKnownMotion(const KnownMotionProblem& problem,
                                                    const EstimationOptions& options) {
  if (std::optional<Error> error = ValidateKnownMotionProblem(problem)) return *error;
  const UnifiedCamera camera(problem.camera);
  const NoiseModel noise = ResolveNoise(problem.measurement_noise.value_or(kDefaultMeasurementNoise), problem.camera);
  Context context{camera, problem, options, noise, KnownMotionObservations(camera, problem, noise), {}, {}};
  const size_t n = problem.pixels_start.size();
  context.judgeable.assign(n, false);
  context.thresholds.assign(n, HUGE_VAL);
  for (size_t j = 0; j < n; ++j) {
    const int views = static_cast<int>(ViewsSeeing(context.observations, static_cast<int>(j)).size());
    context.judgeable[j] = views >= 2;
    if (views > 0) context.thresholds[j] = ChiSquareQuantile(2 * views, kInlierTailProbability);
  }
  auto [degeneracy, reason] = DegeneracyOf(problem);
  if (degeneracy != KnownMotionDegeneracy::kNone) return Unrefined(context, degeneracy, std::move(reason));
  std::vector<std::optional<Candidate>> candidates;
  for (size_t h = 0; h < problem.hypotheses.size(); ++h) {
    candidates.push_back(Refined(context, HypothesisStart(context, static_cast<int>(h))));
  }
  // A translating target's known views give no triangulation (their
  // kinematic baseline is not relative to it).
  if (!problem.target_translates) {
    for (KnownMotionCandidate& start : TriangulatedStarts(context)) {
      candidates.push_back(Refined(context, std::move(start)));
    }
  }
  if (std::none_of(candidates.begin(), candidates.end(),
                   [&](const std::optional<Candidate>& candidate) { return Usable(context, candidate); })) {
    return MakeError(ErrorCode::kTooFewInliers,
                     "no hypothesis keeps " + std::to_string(kMinCorrespondencesPlanar) +
                         " correspondences of the start and of the desired view consistent with the known motion");
  }
  return Assemble(context, candidates);
}

}  // namespace vsplan
