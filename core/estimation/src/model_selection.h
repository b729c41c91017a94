#pragma once
// Torr's Geometric Robust Information Criterion (Torr 1998, "Geometric motion
// segmentation and model selection", eq. 10) for choosing between the
// essential matrix, the homography and the pure rotation:
//   GRIC = sum_i min(e_i^2 / sigma^2, lambda3 (r - d)) + lambda1 d n + lambda2 k
// with r = 4 (two image points), d the model manifold's dimension, k its
// parameter count, lambda1 = ln r, lambda2 = ln(r n), lambda3 = 2. Lower wins.

#include <vector>

namespace vsplan {

struct GricModel {
  int manifold_dimension;  // d: 3 for the essential matrix, 2 for homographies and rotations
  int parameters;          // k: 5 essential, 8 homography, 3 rotation
};

constexpr GricModel kGricEssential{3, 5};
constexpr GricModel kGricHomography{2, 8};
constexpr GricModel kGricRotation{2, 3};

// residuals_px: one per correspondence (all of them, outliers included).
double Gric(const std::vector<double>& residuals_px, double sigma_px, GricModel model);

}  // namespace vsplan
