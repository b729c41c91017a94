#include "model_selection.h"

#include <algorithm>
#include <cmath>

namespace vsplan {

double Gric(const std::vector<double>& residuals_px, double sigma_px, GricModel model) {
  constexpr double kDataDimension = 4.0;  // r
  constexpr double kLambda3 = 2.0;
  const double n = static_cast<double>(residuals_px.size());
  const double cap = kLambda3 * (kDataDimension - model.manifold_dimension);
  double sum = 0.0;
  for (double e : residuals_px) {
    const double normalized = std::isfinite(e) ? (e * e) / (sigma_px * sigma_px) : cap;
    sum += std::min(normalized, cap);
  }
  return sum + std::log(kDataDimension) * model.manifold_dimension * n +
         std::log(kDataDimension * n) * model.parameters;
}

}  // namespace vsplan
