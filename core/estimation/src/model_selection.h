#pragma once
// The choice among the two-view models by nested likelihood-ratio tests
// (Wilks 1938). The models nest: a pure rotation is a plane at infinity, a
// plane is one structure among all. With n correspondences they have
//   rotation 3 + 2n parameters  <  plane 8 + 2n  <  general structure 5 + 3n
// (pose, plane, and 2 per direction or point on the plane, 3 per free point).
// The simpler model stands unless its cost (-2 log likelihood: residuals
// normalized by their covariance, residual_covariance.h, on the same
// correspondences) exceeds the richer one's by more than the chi-square
// quantile of the difference in parameters at kModelTestTailProbability.
//
// Why not GRIC (Torr 1998), which this replaces: its penalty for the general
// structure's extra dimension is ln(4) per point, below the n - 3 that the
// likelihood ratio of a true plane has in expectation, so on 8-12 points it
// chose the general structure for most planar targets (on which the
// essential matrix is degenerate); and with the noise estimated from the
// general model's residuals (n - 5 degrees of freedom) or an assumed 1 px on
// noise-free data, it chose a pure rotation for translations with tens of
// pixels of parallax.

#include <optional>

namespace vsplan {

// In order of complexity.
enum class TwoViewModel { kRotation, kPlane, kGeneral };

// Choosing the richer model when the simpler is true happens with this
// probability; the converse error (a rotation for a real translation) is the
// costly one, so the level is generous.
inline constexpr double kModelTestTailProbability = 0.01;

int ModelParameterCount(TwoViewModel model, int correspondences);

// The costs of each model's best minimum (absent: the model was not fitted).
struct ModelCosts {
  std::optional<double> rotation;
  std::optional<double> plane;
  std::optional<double> general;
};

// The simplest model that the richer ones do not reject, tested in order of
// complexity; nullopt when no model has a cost.
std::optional<TwoViewModel> ChooseModel(const ModelCosts& costs, int correspondences);

}  // namespace vsplan
