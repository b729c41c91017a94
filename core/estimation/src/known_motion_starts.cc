// The starts of EstimateWithKnownMotion (known_motion_steps.h, step 2).

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "estimation_steps.h"
#include "known_motion_steps.h"
#include "pnp.h"
#include "two_view_geometry.h"
#include "vsplan/core/geometry/rotation.h"

namespace vsplan {

namespace {

constexpr double kRadiansPerDegree = M_PI / 180.0;

// The midpoint of the rays of correspondence j in the start and in a view at
// T_start_view (start frame), when both depths are positive.
std::optional<Eigen::Vector3d> Triangulate(const UnifiedCamera& camera, const RelativePose& T_start_view,
                                           const Eigen::Vector3d& bearing_start, const Eigen::Vector2d& pixel_view) {
  const Triangulation triangulation =
      TriangulateMidpoint(T_start_view, {bearing_start, *camera.BackProject(pixel_view)});
  if (triangulation.parallel || !(triangulation.depth_initial > 0.0) || !(triangulation.depth_desired > 0.0)) {
    return std::nullopt;
  }
  return triangulation.point_initial;
}

// Metres per unit of a hypothesis: the median, over the known views'
// observations, of the depth along each point's start ray triangulated with
// its ray in the known view over its depth under the hypothesis.
std::optional<double> TriangulatedScale(const KnownMotionContext& context, const PoseHypothesis& hypothesis) {
  std::vector<double> ratios;
  for (const KnownMotionView& view : context.problem.views) {
    const RelativePose T_start_view{view.R_start_view, view.t_start_view_m};
    for (size_t j = 0; j < view.pixels.size(); ++j) {
      const Eigen::Vector3d& point = hypothesis.points_initial[j];
      if (!view.pixels[j] || !(point.norm() > 0.0)) continue;
      const std::optional<Eigen::Vector3d> triangulated =
          Triangulate(context.camera, T_start_view, point.normalized(), *view.pixels[j]);
      if (triangulated) ratios.push_back(triangulated->norm() / point.norm());
    }
  }
  if (ratios.empty()) return std::nullopt;
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  return ratios[ratios.size() / 2];
}

// The candidate's points put on the plane w^T p = 1, each where its ray from
// the start centre meets it; when a ray misses it in front, the candidate
// keeps free points.
void PutOnPlane(const Eigen::Vector3d& w, KnownMotionCandidate* candidate) {
  std::vector<Eigen::Vector3d> on_plane;
  for (const Eigen::Vector3d& p : candidate->state.points_start) {
    if (p.isZero()) {  // a correspondence without a point: it takes no part
      on_plane.push_back(p);
      continue;
    }
    const double along = w.dot(p.normalized());
    if (!(along > 0.0)) return;
    on_plane.push_back(p.normalized() / along);
  }
  candidate->planar = true;
  candidate->state.plane_start = w;
  candidate->state.points_start = std::move(on_plane);
}

// A candidate at the given desired pose and points, the known views at
// their reported poses.
KnownMotionCandidate CandidateAt(const KnownMotionContext& context, int hypothesis, const ViewPose& desired,
                                 std::vector<Eigen::Vector3d> points) {
  KnownMotionCandidate candidate;
  candidate.hypothesis = hypothesis;
  candidate.state.poses = {ViewPose{}, desired};
  for (const KnownMotionView& view : context.problem.views) {
    candidate.state.poses.push_back({view.R_start_view, view.t_start_view_m});
  }
  candidate.state.points_start = std::move(points);
  candidate.inliers.assign(context.judgeable.size(), false);
  return candidate;
}

// The inliers to start with: the judgeable correspondences with a point
// (`usable`) that project in every view that measures them.
void MarkInliers(const KnownMotionContext& context, const std::vector<bool>& usable, KnownMotionCandidate* candidate) {
  for (size_t j = 0; j < context.judgeable.size(); ++j) {
    candidate->inliers[j] = context.judgeable[j] && usable[j] &&
                            FeatureResidual(context.observations, candidate->state, static_cast<int>(j)).allFinite();
  }
}

// A point for correspondence j from the first two views that measure it, at
// the candidate's poses (start frame).
std::optional<Eigen::Vector3d> TriangulateFirstPair(const KnownMotionContext& context, const MultiViewState& state,
                                                    int j) {
  const std::vector<int> views = ViewsSeeing(context.observations, j);
  if (views.size() < 2) return std::nullopt;
  const ViewPose& a = state.poses[views[0]];
  const ViewPose& b = state.poses[views[1]];
  const RelativePose T_a_b{a.R_start_view.transpose() * b.R_start_view,
                           a.R_start_view.transpose() * (b.t_start_view - a.t_start_view)};
  const std::optional<Eigen::Vector3d> point_a = Triangulate(
      context.camera, T_a_b, *context.camera.BackProject(*(*context.observations.views[views[0]].pixels)[j]),
      *(*context.observations.views[views[1]].pixels)[j]);
  if (!point_a) return std::nullopt;
  return Eigen::Vector3d(a.R_start_view * *point_a + a.t_start_view);
}

// The known view of widest baseline among those that measure
// kMinKnownViewFeatures correspondences.
int WidestBaselineView(const KnownMotionProblem& problem) {
  int widest = 0;
  double largest = -1.0;
  for (size_t k = 0; k < problem.views.size(); ++k) {
    const KnownMotionView& view = problem.views[k];
    const long measured = std::count_if(view.pixels.begin(), view.pixels.end(),
                                        [](const std::optional<Eigen::Vector2d>& pixel) { return pixel.has_value(); });
    if (measured >= kMinKnownViewFeatures && view.t_start_view_m.norm() > largest) {
      largest = view.t_start_view_m.norm();
      widest = static_cast<int>(k);
    }
  }
  return widest;
}

// Every P3P solution of a set of triples of `indices` (Gao et al. 2003; all
// triples of up to kMaxTriplePoints points, else kMaxTriples seeded draws)
// and the PnP of all of them (EPnP: IPPE wants a model planar to rounding,
// which a triangulated one is not). Each pose maps the model's frame into
// the camera's (pnp.h).
std::vector<RelativePose> PnpSolutions(const std::vector<Eigen::Vector2d>& virtual_view,
                                       const std::vector<Eigen::Vector3d>& model, const std::vector<int>& indices,
                                       std::uint64_t seed) {
  constexpr int kMaxTriplePoints = 8;
  constexpr int kMaxTriples = 60;
  std::vector<RelativePose> poses;
  if (const std::optional<RelativePose> all = SolvePnp(virtual_view, model, indices, /*planar_model=*/false)) {
    poses.push_back(*all);
  }
  const auto add_triple = [&](int a, int b, int c) {
    for (const RelativePose& pose : SolveP3p(virtual_view, model, {indices[a], indices[b], indices[c]})) {
      poses.push_back(pose);
    }
  };
  const int m = static_cast<int>(indices.size());
  if (m <= kMaxTriplePoints) {
    for (int a = 0; a < m; ++a)
      for (int b = a + 1; b < m; ++b)
        for (int c = b + 1; c < m; ++c) add_triple(a, b, c);
    return poses;
  }
  std::mt19937_64 rng(seed);
  std::vector<int> order(m);
  for (int draw = 0; draw < kMaxTriples; ++draw) {
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    add_triple(order[0], order[1], order[2]);
  }
  return poses;
}

// The best poses by MSAC on the desired view (at kStartThresholdWidths of the
// image width: a start need only lie in its minimum's basin, and the
// triangulated points are off by what the known view's short baseline
// leaves), at most kMaxTriangulatedStarts that differ by kDistinctStartDeg.
std::vector<RelativePose> BestDistinctPoses(const KnownMotionContext& context, const std::vector<RelativePose>& poses,
                                            const std::vector<Eigen::Vector3d>& model,
                                            const std::vector<int>& indices) {
  constexpr double kStartThresholdWidths = 0.03;
  constexpr int kMaxTriangulatedStarts = 4;
  constexpr double kDistinctStartDeg = 2.0;
  const double threshold_px = kStartThresholdWidths * context.problem.camera.width;
  std::vector<std::pair<double, RelativePose>> scored;
  for (const RelativePose& pose : poses) {
    double score = 0.0;
    for (int j : indices) {
      const double r = PnpReprojectionErrorPx(context.camera, pose, model[j], *context.problem.pixels_desired[j]);
      score += std::min(r * r, threshold_px * threshold_px);
    }
    scored.emplace_back(score, pose);
  }
  std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<RelativePose> distinct;
  for (const auto& scored_pose : scored) {
    // A named reference, not a structured binding: lambdas may not capture
    // bindings before C++20's P1091 (clang 14 refuses it).
    const RelativePose& pose = scored_pose.second;
    const bool seen = std::any_of(distinct.begin(), distinct.end(), [&](const RelativePose& other) {
      return LogSO3(other.R_initial_desired.transpose() * pose.R_initial_desired).norm() <
             kDistinctStartDeg * kRadiansPerDegree;
    });
    if (!seen) distinct.push_back(pose);
    if (static_cast<int>(distinct.size()) == kMaxTriangulatedStarts) break;
  }
  return distinct;
}

// The poses T_desired_start the desired camera may have on `points` (start
// frame, the correspondences `usable` that the desired view measures in
// front of it).
std::vector<RelativePose> DesiredPosesOn(const KnownMotionContext& context, const std::vector<Eigen::Vector3d>& points,
                                         const std::vector<bool>& usable) {
  const KnownMotionProblem& problem = context.problem;
  std::vector<Eigen::Vector2d> virtual_desired(points.size(), Eigen::Vector2d::Zero());
  std::vector<int> indices;
  for (size_t j = 0; j < points.size(); ++j) {
    if (!usable[j] || !problem.pixels_desired[j]) continue;
    const std::optional<Eigen::Vector2d> lifted = context.camera.LiftToVirtualPlane(*problem.pixels_desired[j]);
    if (!lifted) continue;
    virtual_desired[j] = *lifted;
    indices.push_back(static_cast<int>(j));
  }
  if (static_cast<int>(indices.size()) < kMinCorrespondencesPnp) return {};
  return BestDistinctPoses(context, PnpSolutions(virtual_desired, points, indices, context.options.ransac_seed), points,
                           indices);
}

}  // namespace

double TranslationSigmaM(const KnownMotionView& view) {
  return view.sigma.translation_m + view.sigma.translation_fraction * view.t_start_view_m.norm();
}

MultiViewObservations KnownMotionObservations(const UnifiedCamera& camera, const KnownMotionProblem& problem,
                                              const NoiseModel& noise) {
  MultiViewObservations observations;
  observations.camera = &camera;
  observations.views.push_back({&problem.pixels_start, PoseFreedom::kFixed, std::nullopt});
  observations.views.push_back({&problem.pixels_desired,
                                problem.camera_distance_m ? PoseFreedom::kFixedDistance : PoseFreedom::kFree,
                                std::nullopt});
  for (const KnownMotionView& view : problem.views) {
    // A translating target: the kinematic translation is not the camera's
    // relative to it, no prior on it (known_motion_estimation.h).
    const ViewPosePrior prior{{view.R_start_view, view.t_start_view_m},
                              noise.pixel_sigma_px / (view.sigma.rotation_deg * kRadiansPerDegree),
                              problem.target_translates ? 0.0 : noise.pixel_sigma_px / TranslationSigmaM(view)};
    observations.views.push_back({&view.pixels, PoseFreedom::kFree, prior});
  }
  return observations;
}

std::optional<KnownMotionCandidate> HypothesisStart(const KnownMotionContext& context, int h) {
  const PoseHypothesis& hypothesis = context.problem.hypotheses[h];
  const double unit = hypothesis.t_initial_desired.norm();
  const std::optional<double> scale = context.problem.camera_distance_m
                                          ? std::optional<double>(*context.problem.camera_distance_m / unit)
                                          : TriangulatedScale(context, hypothesis);
  if (!scale) return std::nullopt;
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3d& p : hypothesis.points_initial) points.push_back(*scale * p);
  KnownMotionCandidate candidate =
      CandidateAt(context, h, {hypothesis.R_initial_desired, *scale * hypothesis.t_initial_desired}, std::move(points));
  if (hypothesis.plane_initial) {
    PutOnPlane(hypothesis.plane_initial->normal / (*scale * hypothesis.plane_initial->distance), &candidate);
  }
  MarkInliers(context, std::vector<bool>(context.judgeable.size(), true), &candidate);
  return candidate;
}

std::vector<KnownMotionCandidate> TriangulatedStarts(const KnownMotionContext& context) {
  const KnownMotionProblem& problem = context.problem;
  const KnownMotionView& view = problem.views[WidestBaselineView(problem)];
  const RelativePose T_start_view{view.R_start_view, view.t_start_view_m};
  const size_t n = problem.pixels_start.size();
  std::vector<Eigen::Vector3d> points(n, Eigen::Vector3d::Zero());
  std::vector<bool> triangulated(n, false);
  for (size_t j = 0; j < n; ++j) {
    if (!problem.pixels_start[j] || !view.pixels[j]) continue;
    const std::optional<Eigen::Vector3d> point = Triangulate(
        context.camera, T_start_view, *context.camera.BackProject(*problem.pixels_start[j]), *view.pixels[j]);
    if (point) points[j] = *point, triangulated[j] = true;
  }
  const bool planar =
      std::all_of(problem.hypotheses.begin(), problem.hypotheses.end(),
                  [](const PoseHypothesis& hypothesis) { return hypothesis.plane_initial.has_value(); });
  std::vector<KnownMotionCandidate> starts;
  for (const RelativePose& T_desired_start : DesiredPosesOn(context, points, triangulated)) {
    const Eigen::Matrix3d R_start_desired = T_desired_start.R_initial_desired.transpose();
    ViewPose desired{R_start_desired, -R_start_desired * T_desired_start.t_initial_desired};
    std::vector<Eigen::Vector3d> scaled = points;
    if (problem.camera_distance_m) {
      // The known distance sets the scale; the known motion's gave the start.
      const double scale = *problem.camera_distance_m / desired.t_start_view.norm();
      desired.t_start_view *= scale;
      for (Eigen::Vector3d& p : scaled) p *= scale;
    }
    KnownMotionCandidate candidate = CandidateAt(context, kFromKnownViews, desired, std::move(scaled));
    std::vector<bool> usable = triangulated;
    for (size_t j = 0; j < n; ++j) {
      if (usable[j]) continue;
      const std::optional<Eigen::Vector3d> point = TriangulateFirstPair(context, candidate.state, static_cast<int>(j));
      if (point) candidate.state.points_start[j] = *point, usable[j] = true;
    }
    if (planar && std::count(usable.begin(), usable.end(), true) >= 3) {
      const ScenePlane plane = LeastSquaresPlane(candidate.state.points_start, InlierIndices(usable));
      PutOnPlane(plane.normal / plane.distance, &candidate);
    }
    MarkInliers(context, usable, &candidate);
    starts.push_back(std::move(candidate));
  }
  return starts;
}

double HypothesisUnit(const KnownMotionContext& context, const KnownMotionCandidate& candidate) {
  const int h = candidate.hypothesis == kFromKnownViews ? 0 : candidate.hypothesis;
  return context.problem.hypotheses[h].t_initial_desired.norm();
}

}  // namespace vsplan
