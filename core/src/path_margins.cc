#include "vsplan/core/path_margins.h"

#include <cmath>

#include "vsplan/core/interval_minimum.h"
#include "vsplan/core/result.h"

namespace vsplan {

namespace {

Polynomial Constant(double value) { return Polynomial(std::vector<double>{value}); }

PathMargin Smaller(const PathMargin& a, const PathMargin& b) { return b.value < a.value ? b : a; }

}  // namespace

PathMargin MinimumOfRatio(const Polynomial& numerator, const Polynomial& denominator) {
  const auto ratio = [&](double w) { return numerator.Evaluate(w) / denominator.Evaluate(w); };
  PathMargin best{ratio(0.0), 0.0};
  best = Smaller(best, {ratio(1.0), 1.0});
  const Polynomial critical = numerator.Derivative() * denominator - numerator * denominator.Derivative();
  if (critical.IsZero()) return best;  // the ratio is constant
  for (double w : RealRootsOnUnitInterval(critical)) best = Smaller(best, {ratio(w), w});
  return best;
}

PathMargin DepthMargin(const CameraPath& path, const Eigen::Vector3d& h_initial) {
  return MinimumOfRatio(path.ScaledPointPolynomials(h_initial)[2], path.EulerParameterNormSquared());
}

PathMargin PinholeImageMargin(const CameraPath& path, const UnifiedCamera& camera, const Eigen::Vector3d& h_initial) {
  VSPLAN_CHECK(camera.xi() == 0.0);
  const CameraIntrinsics& k = camera.intrinsics();
  const std::array<Polynomial, 3> c = path.ScaledPointPolynomials(h_initial);
  // u = (fx c_x + skew c_y) / c_z + cx and v = fy c_y / c_z + cy, so each
  // distance to a side is a ratio over c_z.
  const Polynomial u_times_depth = k.fx * c[0] + k.skew * c[1] + k.cx * c[2];
  const Polynomial v_times_depth = k.fy * c[1] + k.cy * c[2];
  PathMargin best = MinimumOfRatio(u_times_depth, c[2]);                                // u - 0
  best = Smaller(best, MinimumOfRatio((k.width - 1.0) * c[2] - u_times_depth, c[2]));   // (width - 1) - u
  best = Smaller(best, MinimumOfRatio(v_times_depth, c[2]));                            // v - 0
  best = Smaller(best, MinimumOfRatio((k.height - 1.0) * c[2] - v_times_depth, c[2]));  // (height - 1) - v
  return best;
}

PathMargin ObstacleMargin(const CameraPath& path, const Eigen::Vector3d& center_initial, double safe_distance_m) {
  const std::array<Polynomial, 3> t = path.TranslationPolynomials();
  Polynomial distance_squared;
  for (int k = 0; k < 3; ++k) {
    const Polynomial d = t[k] - Constant(center_initial(k));
    distance_squared += d * d;
  }
  const IntervalMinimum minimum = MinimumOnUnitInterval(distance_squared);
  return {std::sqrt(std::max(minimum.value, 0.0)) - safe_distance_m, minimum.w};
}

PathMargin WorkspaceMargin(const CameraPath& path, const Eigen::Vector3d& normal_initial, double offset_m) {
  const std::array<Polynomial, 3> t = path.TranslationPolynomials();
  const Polynomial signed_distance =
      normal_initial(0) * t[0] + normal_initial(1) * t[1] + normal_initial(2) * t[2] - Constant(offset_m);
  const IntervalMinimum minimum = MinimumOnUnitInterval(signed_distance);
  return {minimum.value, minimum.w};
}

}  // namespace vsplan
