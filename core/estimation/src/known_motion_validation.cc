// ValidateKnownMotionProblem (known_motion_estimation.h): every field named
// in the message, before any estimation.

#include <algorithm>
#include <cmath>
#include <string>

#include "estimation_steps.h"
#include "vsplan/core/estimation/known_motion_estimation.h"

namespace vsplan {

namespace {

// The measured pixels of one view; `name` as a message says it ("start"),
// `field` its pointer ("/pixels_start").
std::optional<Error> ValidatePixels(const UnifiedCamera& camera, const ViewPixels& pixels, const std::string& name,
                                    const std::string& field) {
  for (size_t j = 0; j < pixels.size(); ++j) {
    if (!pixels[j]) continue;
    if (std::optional<Error> error =
            ValidatePixel(camera, *pixels[j], "correspondence " + std::to_string(j) + " (" + name + ")",
                          field + "/" + std::to_string(j))) {
      return error;
    }
  }
  return std::nullopt;
}

int CountMeasured(const ViewPixels& pixels) {
  int count = 0;
  for (const std::optional<Eigen::Vector2d>& pixel : pixels) count += pixel ? 1 : 0;
  return count;
}

bool PositiveFinite(double x) { return std::isfinite(x) && x > 0.0; }

std::optional<Error> ValidateView(const UnifiedCamera& camera, const KnownMotionView& view, int k) {
  const std::string field = "/views/" + std::to_string(k);
  if (!IsRotation(view.R_start_view)) {
    return MakeError(
        ErrorCode::kInvalidPosePrior,
        "view " + std::to_string(k) + ": R_start_view must be a rotation (orthonormal to 1e-6, determinant +1)",
        field + "/R_start_view");
  }
  if (!view.t_start_view_m.allFinite()) {
    return MakeError(ErrorCode::kInvalidPosePrior, "view " + std::to_string(k) + ": t_start_view_m must be finite",
                     field + "/t_start_view_m");
  }
  const KinematicSigma& sigma = view.sigma;
  if (!PositiveFinite(sigma.rotation_deg) || !PositiveFinite(sigma.translation_m) ||
      !std::isfinite(sigma.translation_fraction) || sigma.translation_fraction < 0.0) {
    return MakeError(ErrorCode::kInvalidPosePrior,
                     "view " + std::to_string(k) +
                         ": the kinematic sigmas must be finite, rotation_deg and translation_m > 0, "
                         "translation_fraction >= 0",
                     field + "/sigma");
  }
  return ValidatePixels(camera, view.pixels, "view " + std::to_string(k), field + "/pixels");
}

std::optional<Error> ValidateHypothesis(const PoseHypothesis& hypothesis, int h) {
  const std::string field = "/hypotheses/" + std::to_string(h);
  const bool finite_points = std::all_of(hypothesis.points_initial.begin(), hypothesis.points_initial.end(),
                                         [](const Eigen::Vector3d& p) { return p.allFinite(); });
  if (!IsRotation(hypothesis.R_initial_desired) || !hypothesis.t_initial_desired.allFinite() || !finite_points) {
    return MakeError(ErrorCode::kDegenerateGeometry,
                     "hypothesis " + std::to_string(h) + " is not a finite pose with finite points", field);
  }
  if (!(hypothesis.t_initial_desired.norm() > 0.0)) {
    return MakeError(ErrorCode::kMethodUnsupported,
                     "hypothesis " + std::to_string(h) +
                         " is a pure rotation: its points are directions, with no depth for a known motion to scale",
                     field + "/t_initial_desired");
  }
  return std::nullopt;
}

}  // namespace

std::optional<Error> ValidateKnownMotionProblem(const KnownMotionProblem& problem) {
  if (std::optional<Error> error = ValidateIntrinsics(problem.camera)) return WithFieldPrefix(*error, "/camera");
  if (problem.measurement_noise) {
    if (std::optional<Error> error = ValidateMeasurementNoise(*problem.measurement_noise))
      return WithFieldPrefix(*error, "/measurement_noise");
  }
  const size_t n = problem.pixels_start.size();
  VSPLAN_CHECK(problem.pixels_desired.size() == n);
  VSPLAN_CHECK(!problem.views.empty() && !problem.hypotheses.empty());
  for (const KnownMotionView& view : problem.views) VSPLAN_CHECK(view.pixels.size() == n);
  for (const PoseHypothesis& hypothesis : problem.hypotheses) VSPLAN_CHECK(hypothesis.points_initial.size() == n);
  const int start = CountMeasured(problem.pixels_start), desired = CountMeasured(problem.pixels_desired);
  if (std::min(start, desired) < kMinCorrespondencesPlanar) {
    return MakeError(ErrorCode::kTooFewCorrespondences,
                     "the start view measures " + std::to_string(start) + " correspondences and the desired view " +
                         std::to_string(desired) + "; each needs at least " + std::to_string(kMinCorrespondencesPlanar),
                     "/correspondences");
  }
  const UnifiedCamera camera(problem.camera);
  if (auto error = ValidatePixels(camera, problem.pixels_start, "start", "/pixels_start")) return error;
  if (auto error = ValidatePixels(camera, problem.pixels_desired, "desired", "/pixels_desired")) return error;
  for (size_t k = 0; k < problem.views.size(); ++k) {
    if (auto error = ValidateView(camera, problem.views[k], static_cast<int>(k))) return error;
  }
  for (size_t h = 0; h < problem.hypotheses.size(); ++h) {
    if (auto error = ValidateHypothesis(problem.hypotheses[h], static_cast<int>(h))) return error;
  }
  if (problem.target_translates && !problem.camera_distance_m) {
    return MakeError(ErrorCode::kInvalidScale,
                     "a translating target needs camera_distance_m: the kinematics' translation does not measure the "
                     "camera relative to it, so nothing else fixes the scale",
                     "/camera_distance_m");
  }
  if (problem.camera_distance_m && !PositiveFinite(*problem.camera_distance_m)) {
    return MakeError(ErrorCode::kInvalidScale, "camera_distance_m must be a finite positive number of metres",
                     "/camera_distance_m");
  }
  return std::nullopt;
}

}  // namespace vsplan
