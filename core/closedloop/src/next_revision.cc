#include "vsplan/core/closedloop/next_revision.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "vsplan/core/closedloop/frame_change.h"
#include "vsplan/core/closedloop/hypothesis_scenes.h"
#include "vsplan/core/estimation/known_motion_views.h"
#include "vsplan/core/geometry/rotation.h"
#include "vsplan/core/planners/plan_camera_motion.h"

namespace vsplan {

namespace {

using SteadyClock = std::chrono::steady_clock;

// Longer budgets are treated as unbounded (no time_point arithmetic overflows).
constexpr double kMaxTimeLimitMs = 1e12;

SteadyClock::time_point DeadlineOf(const PlannerOptions& planner) {
  return SteadyClock::now() +
         std::chrono::duration_cast<SteadyClock::duration>(
             std::chrono::duration<double, std::milli>(std::min(planner.time_limit_ms, kMaxTimeLimitMs)));
}

double MillisecondsLeft(SteadyClock::time_point deadline) {
  return std::max(1.0, std::chrono::duration<double, std::milli>(deadline - SteadyClock::now()).count());
}

// The plan of a scene within what is left of the budget.
Result<Plan> PlanWithin(const PlanningScene& scene, const PlanConstraints& constraints, PlannerOptions options,
                        SteadyClock::time_point deadline) {
  options.time_limit_ms = MillisecondsLeft(deadline);
  return PlanCameraMotion(scene, constraints, options);
}

// An unambiguous two-view estimate: its plan, image tracking from the start.
Result<NextRevision> PlanFromTwoViews(const NextRevisionInput& input, RelativePoseEstimate estimate,
                                      SteadyClock::time_point deadline) {
  NextRevision revision;
  revision.run.estimate = std::move(estimate);
  revision.run.scene = MakePlanningScene(input.problem, revision.run.estimate);
  revision.run.constraints = input.constraints;
  revision.run.options = input.planner;
  Result<Plan> plan = PlanWithin(revision.run.scene, input.constraints, input.planner, deadline);
  if (!plan.ok()) return plan.error();
  revision.run.plan = std::move(plan).value();
  return revision;
}

// The probe as a plan: method kProbe, the probe's path, the chosen
// hypothesis' scene, the certificate with the smallest slack.
Plan ProbeAsPlan(const ProbePlan& probe) {
  Plan plan;
  plan.status = PlanStatus::kCertified;
  plan.method = PlannerMethod::kProbe;
  plan.path = probe.path;
  const auto weakest = std::min_element(
      probe.certificates.begin(), probe.certificates.end(),
      [](const PathCertificate& a, const PathCertificate& b) { return a.smallest_slack() < b.smallest_slack(); });
  if (weakest != probe.certificates.end()) plan.certificate = *weakest;
  plan.solver = {"probe", "certified", probe.refinement_steps, probe.certifications};
  plan.planning_ms = probe.planning_ms;
  return plan;
}

// The probe from a camera (the frame of `problem`'s initial view, at
// T_start_initial) certified under every hypothesis of `estimate`; the
// constraints are the start frame's.
Result<NextRevision> ProbeFrom(const NextRevisionInput& input, const EstimationProblem& problem,
                               RelativePoseEstimate estimate, const Eigen::Isometry3d& T_start_initial,
                               SteadyClock::time_point deadline) {
  std::vector<std::vector<Eigen::Vector3d>> structures;
  for (const PoseHypothesis& hypothesis : estimate.hypotheses) structures.push_back(hypothesis.points_initial);
  const std::vector<PlanningScene> scenes = MakeHypothesisScenes(problem, estimate, structures);
  const PlanConstraints constraints = ConstraintsInFrame(input.constraints, T_start_initial);
  ProbeOptions options = input.probe;
  options.deadline = deadline;
  Result<ProbePlan> probe = PlanProbe(scenes, constraints, options);
  if (!probe.ok()) return probe.error();
  NextRevision revision;
  revision.kind = RevisionKind::kProbe;
  revision.T_start_initial = T_start_initial;
  revision.run.estimate = std::move(estimate);
  revision.run.scene = scenes.front();
  revision.run.constraints = constraints;
  revision.run.options = input.planner;
  revision.run.options.method = PlannerMethod::kProbe;
  revision.run.plan = ProbeAsPlan(probe.value());
  revision.probe = std::move(probe).value();
  return revision;
}

// An ambiguous two-view estimate: the probe from the start.
Result<NextRevision> PlanProbeRevision(const NextRevisionInput& input, RelativePoseEstimate estimate,
                                       SteadyClock::time_point deadline) {
  return ProbeFrom(input, input.problem, std::move(estimate), Eigen::Isometry3d::Identity(), deadline);
}

// The known-motion problem of the views: the belief's hypothesis, or every
// two-view hypothesis, refined on the start, desired and known views.
KnownMotionProblem KnownMotionProblemOf(const NextRevisionInput& input, const RelativePoseEstimate& two_view) {
  KnownMotionProblem problem;
  problem.camera = input.problem.camera;
  problem.measurement_noise = input.problem.measurement_noise;
  problem.pixels_start = MeasuredPixels(input.problem.pixels_initial);
  problem.pixels_desired = MeasuredPixels(input.problem.pixels_desired);
  for (const LoopView& view : input.views)
    problem.views.push_back({view.pixels, view.T_start_view.linear(), view.T_start_view.translation(), view.sigma});
  if (input.belief) {
    problem.hypotheses = {input.belief->hypotheses.at(input.belief->chosen).refined};
  } else {
    // Free scale: EstimateOnViews decides whether the request's distance
    // fixes it.
    problem.hypotheses = two_view.hypotheses;
  }
  return problem;
}

// The pixels of a start as a correspondence-ordered list the target-model
// problem reads, and the start itself: the last view at rest when not given.
RevisionStart StartOf(const NextRevisionInput& input) {
  if (input.start) return *input.start;
  const LoopView& last = input.views.back();
  return {last.T_start_view, last.pixels, std::nullopt};
}

// The options of a revision that begins at `start`: a moving start is
// max–min at the moving-start degrees with the velocity as its initial rate.
PlannerOptions OptionsFrom(const PlannerOptions& request, const RevisionStart& start) {
  PlannerOptions options = request;
  if (!start.velocity) return options;
  options.method = PlannerMethod::kMaxMin;
  options.rotation_degree = std::max(options.rotation_degree, kMovingStartRotationDegree);
  options.translation_degree = std::max(options.translation_degree, kMovingStartTranslationDegree);
  options.initial_rate = start.velocity;
  return options;
}

// The scene of the target-model problem with every feature named by its
// correspondence in the request, as the robot measures it.
void RenameCorrespondences(const std::vector<int>& correspondences, PlanningScene* scene) {
  for (int& index : scene->correspondence_index) index = correspondences.at(static_cast<std::size_t>(index));
}

// The estimate of the target-model problem indexed as the request is (the
// plan's features and the stored estimate name the request's
// correspondences): a correspondence the start view does not measure gets
// the belief's point in the start camera at the estimated pose, not an
// inlier.
void IndexAsTheRequest(const KnownMotionEstimate& belief, const RevisionStart& start,
                       const std::vector<int>& correspondences, RelativePoseEstimate* estimate) {
  // A translating target: the camera relative to it is the kinematic pose
  // less the target's offset at the latest view.
  const EstimateInView in_view = ExpressInView(belief, start.T_start_camera.linear(),
                                               start.T_start_camera.translation() - LatestTargetOffsetM(belief));
  const std::size_t count = in_view.target_model_desired.size();
  std::vector<Eigen::Vector3d> points(count);
  std::vector<bool> inliers(count, false);
  for (std::size_t j = 0; j < count; ++j)
    points[j] = estimate->R_initial_desired * in_view.target_model_desired[j] + estimate->t_initial_desired;
  for (std::size_t k = 0; k < correspondences.size(); ++k) {
    const auto j = static_cast<std::size_t>(correspondences[k]);
    points[j] = estimate->points_initial.at(k);
    inliers[j] = estimate->inliers.at(k);
  }
  for (int& index : estimate->rejected) index = correspondences.at(static_cast<std::size_t>(index));
  estimate->points_initial = std::move(points);
  estimate->inliers = std::move(inliers);
}

// Plans from `start` on the refined belief.
Result<NextRevision> PlanFromBelief(const NextRevisionInput& input, KnownMotionEstimate belief,
                                    SteadyClock::time_point deadline) {
  const RevisionStart start = StartOf(input);
  Result<TargetModelProblem> model =
      TargetModelProblemInView(belief, input.problem.camera, start.pixels, MeasuredPixels(input.problem.pixels_desired),
                               input.problem.measurement_noise);
  if (!model.ok()) return model.error();
  EstimationOptions estimation;
  estimation.deadline = deadline;
  Result<RelativePoseEstimate> estimate = EstimateRelativePose(model->problem, estimation);
  if (!estimate.ok()) return estimate.error();
  NextRevision revision;
  revision.T_start_initial = start.T_start_camera;
  revision.run.estimate = std::move(estimate).value();
  revision.run.scene = MakePlanningScene(model->problem, revision.run.estimate);
  RenameCorrespondences(model->correspondences, &revision.run.scene);
  IndexAsTheRequest(belief, start, model->correspondences, &revision.run.estimate);
  revision.run.constraints = ConstraintsInFrame(input.constraints, start.T_start_camera);
  revision.run.options = OptionsFrom(input.planner, start);
  Result<Plan> plan = PlanWithin(revision.run.scene, revision.run.constraints, revision.run.options, deadline);
  if (!plan.ok()) return plan.error();
  revision.run.plan = std::move(plan).value();
  revision.belief = std::move(belief);
  return revision;
}

// Whether the kinematics refute the request's distance: the desired camera's
// distance they measure is more than kScaleRefutedSigmas of its uncertainty
// (calibration included) from the stated one.
constexpr double kScaleRefutedSigmas = 3.0;
bool RefutesDistance(const KnownMotionEstimate& measured, double stated_distance_m) {
  if (!measured.metric || !measured.metres_per_unit || !measured.uncertainty ||
      !measured.uncertainty->metres_per_unit_with_calibration)
    return false;
  const double distance_m = measured.t_start_desired.norm();
  const double sigma_m =
      *measured.uncertainty->metres_per_unit_with_calibration / *measured.metres_per_unit * distance_m;
  return std::abs(distance_m - stated_distance_m) > kScaleRefutedSigmas * sigma_m;
}

// The estimate on the robot's views. The scale is the kinematics' own
// measurement unless the request states a distance that it does not
// refute: a calibrated arm measures its translation (to 0.1 %, the
// simulator's default), but over a short baseline (a probe's, or the first
// second of a plan) it measures the scale to a few per cent at best, where a
// stated distance may be exact. A stated distance the measurement refutes
// (a user off by 20 %) loses to the measurement; one it does not refute
// fixes the scale (kFixedDistance), as does any stated distance when the
// views fix no scale at all.
// *measured_fits: whether the measured scale's estimate fits the views.
Result<KnownMotionEstimate> EstimateOnStillTarget(const NextRevisionInput& input, const RelativePoseEstimate& two_view,
                                                  const EstimationOptions& options, bool* measured_fits) {
  KnownMotionProblem problem = KnownMotionProblemOf(input, two_view);
  Result<KnownMotionEstimate> measured = EstimateWithKnownMotion(problem, options);
  *measured_fits = measured.ok() && measured->fits;
  const std::optional<double> stated = input.problem.camera_distance_m;
  if (input.belief || !stated || (measured.ok() && measured->separated && RefutesDistance(*measured, *stated)))
    return measured;
  problem.camera_distance_m = stated;
  Result<KnownMotionEstimate> fixed = EstimateWithKnownMotion(problem, options);
  // The stated distance, unless it spoils what the measured scale settles.
  const bool fixed_settles = fixed.ok() && fixed->separated;
  const bool measured_settles = measured.ok() && measured->separated;
  if (fixed_settles || !measured_settles) return fixed.ok() || !measured.ok() ? std::move(fixed) : std::move(measured);
  return measured;
}

// A belief refined on a replan's views (the start, the desired and the last
// few, not the probe's) may leave another minimum beside the belief's that
// these views cannot reject. The probe's views rejected it once: the
// belief's minimum stands when it is the best the views found and fits
// them, not when another minimum is better or the best does not fit.
bool BeliefStands(const NextRevisionInput& input, const KnownMotionEstimate& refined) {
  if (!input.belief || !refined.fits || refined.degeneracy != KnownMotionDegeneracy::kNone) return false;
  const KnownMotionHypothesis& from_belief = refined.hypotheses.at(0);
  return refined.chosen == 0 || from_belief.same_minimum_as == refined.chosen;
}

// The views on a target that may have translated (known_motion_estimation.h,
// target_translates): the kinematics' rotations only, the stated distance
// the scale.
Result<KnownMotionEstimate> EstimateOnTranslatingTarget(const NextRevisionInput& input,
                                                        const RelativePoseEstimate& two_view,
                                                        const EstimationOptions& options) {
  KnownMotionProblem problem = KnownMotionProblemOf(input, two_view);
  problem.target_translates = true;
  problem.camera_distance_m = input.problem.camera_distance_m;
  return EstimateWithKnownMotion(problem, options);
}

bool Settles(const NextRevisionInput& input, const Result<KnownMotionEstimate>& estimate) {
  return estimate.ok() && estimate->fits && (estimate->separated || BeliefStands(input, estimate.value()));
}

// The estimate on the robot's views: on a still target first. When the
// views do not fit it even with the scale free — the kinematics'
// translation and the views disagree beyond their noise whatever the
// distance: a target that moved (a conveyor, a part pushed) or a kinematic
// fault — and the request states a distance, on a translating target
// (known_motion_estimation.h, target_translates: the kinematics' rotations
// only, the stated distance the scale), taken when it settles the estimate;
// it says so (target_translates, the offset it found with its sigma). A
// still target that fits with its scale free is never replaced: a wrong
// stated distance is the measured scale's to refute (Scale, above), and a
// translating target, free to absorb any translation, would keep it. Each
// estimate decides afresh (a belief's model is not kept), so a drift that
// stops, or a distance the motion refutes later, is seen. Without a stated
// distance nothing fixes a translating target's scale, and the still
// target's verdict stands.
//
// Not detected: a motion that a still target absorbs — the views of a
// plane by few points fit a still target at a slightly wrong pose (a 30 mm
// offset, 3 and 7 degrees in next_revision_test), and an offset along the
// known translation is a scale error no view refutes. The replans'
// estimate checks see the motion as it grows.
Result<KnownMotionEstimate> EstimateOnViews(const NextRevisionInput& input, const RelativePoseEstimate& two_view,
                                            const EstimationOptions& options) {
  bool measured_fits = false;
  Result<KnownMotionEstimate> still = EstimateOnStillTarget(input, two_view, options, &measured_fits);
  if (!input.problem.camera_distance_m || measured_fits || Settles(input, still)) return still;
  Result<KnownMotionEstimate> translating = EstimateOnTranslatingTarget(input, two_view, options);
  if (Settles(input, translating)) return translating;
  if (still.ok() && translating.ok() && !translating->reason.empty())
    still->reason +=
        "; as a translating target (the kinematics' rotations, the stated distance): " + translating->reason;
  return still;
}

}  // namespace

const char* RevisionKindName(RevisionKind kind) { return kind == RevisionKind::kProbe ? "probe" : "plan"; }

// The minima the views left, each refined hypothesis that stands for its own
// (finite cost, not the same minimum as another), in the estimate's order
// (the chosen first).
std::vector<int> DistinctMinima(const KnownMotionEstimate& estimate) {
  std::vector<int> minima = {estimate.chosen};
  for (int h = 0; h < static_cast<int>(estimate.hypotheses.size()); ++h) {
    const KnownMotionHypothesis& hypothesis = estimate.hypotheses[h];
    if (h != estimate.chosen && std::isfinite(hypothesis.refined.cost) && !hypothesis.same_minimum_as)
      minima.push_back(h);
  }
  return minima;
}

// Hypothesis h of a known-motion estimate seen from the camera at
// (R_start_view, t_start_view): its desired pose and points in that frame.
PoseHypothesis HypothesisInView(const KnownMotionEstimate& estimate, int h, const Eigen::Matrix3d& R_start_view,
                                const Eigen::Vector3d& t_start_view) {
  KnownMotionEstimate minimum = estimate;
  minimum.R_start_desired = estimate.hypotheses[h].refined.R_initial_desired;
  minimum.t_start_desired = estimate.hypotheses[h].refined.t_initial_desired;
  minimum.points_start = estimate.hypotheses[h].refined.points_initial;
  const EstimateInView view = ExpressInView(minimum, R_start_view, t_start_view);
  PoseHypothesis hypothesis = estimate.hypotheses[h].refined;
  hypothesis.R_initial_desired = view.R_view_desired;
  hypothesis.t_initial_desired = view.t_view_desired;
  hypothesis.points_initial = view.points_view;
  hypothesis.plane_initial.reset();
  return hypothesis;
}

// The views' minima as a two-view estimate from the last view: its pixels
// the initial ones (a feature it does not measure takes no part), each
// minimum's desired pose and points in that camera's frame (the kinematic
// pose; a translating target's less its offset there).
std::pair<EstimationProblem, RelativePoseEstimate> MinimaInView(const NextRevisionInput& input,
                                                                const KnownMotionEstimate& estimate,
                                                                const RevisionStart& start) {
  const Eigen::Matrix3d R_start_view = start.T_start_camera.linear();
  const Eigen::Vector3d t_start_view = start.T_start_camera.translation() - LatestTargetOffsetM(estimate);
  RelativePoseEstimate in_view;
  in_view.method = estimate.hypotheses.at(estimate.chosen).refined.plane_initial ? EstimationMethod::kHomography
                                                                                 : EstimationMethod::kEssential;
  in_view.has_depth = true;
  in_view.metric = estimate.metric;
  in_view.ambiguous = true;
  for (const int h : DistinctMinima(estimate))
    in_view.hypotheses.push_back(HypothesisInView(estimate, h, R_start_view, t_start_view));
  const PoseHypothesis& chosen = in_view.hypotheses.front();
  in_view.R_initial_desired = chosen.R_initial_desired;
  in_view.t_initial_desired = chosen.t_initial_desired;
  in_view.points_initial = chosen.points_initial;
  EstimationProblem problem = input.problem;
  in_view.inliers = estimate.inliers;
  for (std::size_t j = 0; j < problem.pixels_initial.size(); ++j) {
    const std::optional<Eigen::Vector2d>& pixel = start.pixels.at(j);
    if (pixel) {
      problem.pixels_initial[j] = *pixel;
    } else {
      in_view.inliers[j] = false;
    }
  }
  in_view.num_inliers = static_cast<int>(std::count(in_view.inliers.begin(), in_view.inliers.end(), true));
  if (estimate.metric) problem.camera_distance_m = chosen.t_initial_desired.norm();
  return {std::move(problem), std::move(in_view)};
}

// The views left several minima and the execution may probe again: the next
// probe from the last view; nullopt when there is nothing to separate.
std::optional<Result<NextRevision>> ProbeAgain(const NextRevisionInput& input, const KnownMotionEstimate& estimate,
                                               SteadyClock::time_point deadline) {
  if (input.probes_left <= 0 || input.belief || input.start || DistinctMinima(estimate).size() < 2) return std::nullopt;
  const RevisionStart start = StartOf(input);
  auto [problem, in_view] = MinimaInView(input, estimate, start);
  if (in_view.num_inliers < kMinCorrespondencesPlanar) return std::nullopt;
  return ProbeFrom(input, problem, std::move(in_view), start.T_start_camera, deadline);
}

Result<NextRevision> PlanNextRevision(const NextRevisionInput& input, const EstimationOptions& options) {
  const SteadyClock::time_point deadline = DeadlineOf(input.planner);
  EstimationOptions bounded = options;
  if (!bounded.deadline || *bounded.deadline > deadline) bounded.deadline = deadline;
  Result<RelativePoseEstimate> two_view = EstimateRelativePose(input.problem, bounded);
  if (!two_view.ok()) return two_view.error();
  if (input.views.empty() && !input.belief) {
    if (two_view->ambiguous) return PlanProbeRevision(input, std::move(two_view).value(), deadline);
    return PlanFromTwoViews(input, std::move(two_view).value(), deadline);
  }
  // A belief is refined on the views the robot made since.
  VSPLAN_CHECK(!input.views.empty());
  Result<KnownMotionEstimate> belief = EstimateOnViews(input, two_view.value(), bounded);
  if (!belief.ok()) return belief.error();
  if (!belief->separated && !BeliefStands(input, belief.value())) {
    const std::string why = "the robot's views do not settle the estimate: " +
                            (belief->reason.empty() ? std::string("no hypothesis is rejected") : belief->reason);
    std::optional<Result<NextRevision>> again = ProbeAgain(input, belief.value(), deadline);
    if (again && again->ok()) return std::move(*again);
    return Error{ErrorCode::kProbeNotSeparating,
                 again ? why + "; and no further probe: " + again->error().message : why, ""};
  }
  return PlanFromBelief(input, std::move(belief).value(), deadline);
}

}  // namespace vsplan
