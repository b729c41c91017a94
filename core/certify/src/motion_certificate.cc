// CertifySampledMotion (motion_certificate.h): branch and bound over each step of
// the held-twist motion with rigorous derivative bounds.
//
// On a sub-interval [a, b] of step k (h = b - a) the twist (v, omega) is
// constant, and for a target point h_i the camera-frame point c = R^T (h_i - t)
// obeys ċ = -omega x c - v and c̈ = -omega x ċ. With
//   C  >= |c| = |h_i - t|          ((|c_a| + |c_b| + |v| h) / 2: |ṫ| = |v|),
//   D1 = |omega| C + |v| >= |ċ|,   D2 = |omega| D1 >= |c̈|,
//   Z  <= c_z                      ((Z_a + Z_b - D1 h) / 2),
// the pinhole pixel p / Z with p = fx X + skew Y (or fy Y), K = max(1, |(fx, skew)|),
// has |(p/Z)'| <= K C D1 / Z^2 and |(p/Z)''| <= K (C D2 / Z^2 + 2 C D1^2 / Z^3)
// (the numerators are 2x2 determinants of (p/K, Z) and its derivatives,
// bounded by products of norms). The correction of Chesi (28) is linear in
// w = s / (N Ts) and adds |Delta correction| / (N Ts) to the first bound only.
// Depth: |g'| <= D1, |g''| <= D2. Workspace: |g'| <= |v|, |g''| <= |omega||v|.
// Obstacle |t - centre|: |g'| <= |v|, |g''| <= |omega||v| + |v|^2 / dist.
// Dead zone: first order only, |g'| <= |pixel'|.
//
// From the end values and the bounds L1 >= |g'|, L2 >= |g''| the minimum on
// the interval is at least the larger of
//   (g_a + g_b - L1 h) / 2                                 (two cones),
//   min_s g_a + (g_b - g_a) s / h - L2 s (h - s) / 2       (interpolation error),
// and intervals are halved until the bound is within the resolution of the
// best sample (or proves the requirement), so the work concentrates at the
// minimum.

#include "motion_certificate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace vsplan {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// The certified bound is within this fraction of the atom's reference of the
// best sample (1e-6 of half the image side is a fraction of a millipixel).
constexpr double kResolution = 1e-6;
// Allowance for the rounding of the evaluated end values, as a fraction of
// the reference (they are computed to ~1e-15 relative).
constexpr double kRoundingAllowance = 1e-12;
constexpr int kMaxDepth = 40;

// What a bound on an interval needs from its ends.
struct EndPoint {
  double time_s = 0.0;
  double value = 0.0;
  bool defined = true;
  double point_norm = 0.0;  // |c| (feature atoms)
  double depth = 0.0;       // c_z (feature atoms)
  double distance = 0.0;    // |t - centre| (obstacles)
};

struct Interval {
  int step;
  EndPoint a, b;
  int depth;
};

class AtomOnMotion {
 public:
  AtomOnMotion(const SampledMotion& motion, const PlanningScene& scene, const ConstraintAtom& atom)
      : motion_(motion), scene_(scene), atom_(atom), k_(scene.camera.intrinsics()) {
    duration_s_ = MotionDuration(motion);
  }

  EndPoint AtSample(int sample) const {
    return Evaluate(sample * motion_.sample_period_s, motion_.R_initial_camera[sample],
                    motion_.t_initial_camera[sample]);
  }

  EndPoint InStep(int step, double time_s) const {
    const MotionPose pose = PoseInStep(motion_, step, time_s - step * motion_.sample_period_s);
    return Evaluate(time_s, pose.R_initial_camera, pose.t_initial_camera);
  }

  // A rigorous lower bound of the atom on the interval. Where an end is not
  // projectable the atom takes its sentinel -reference (the interval is not
  // split further: the sampled minimum already holds the sentinel).
  double LowerBound(const Interval& in) const {
    if (!in.a.defined || !in.b.defined) return -atom_.reference;
    const double h = in.b.time_s - in.a.time_s;
    double L1 = kInfinity, L2 = kInfinity;
    DerivativeBounds(in, h, &L1, &L2);
    const double allowance = kRoundingAllowance * atom_.reference;
    return std::max(ConeBound(in.a.value, in.b.value, h, L1), InterpolationBound(in.a.value, in.b.value, h, L2)) -
           allowance;
  }

 private:
  EndPoint Evaluate(double time_s, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) const {
    EndPoint e;
    e.time_s = time_s;
    const double w = time_s / duration_s_;
    if (!IsFeatureAtom(atom_)) {
      if (atom_.kind == ConstraintKind::kWorkspace) {
        e.value = atom_.vector_initial.dot(t) - atom_.offset_m;
      } else {
        e.distance = (t - atom_.vector_initial).norm();
        e.value = e.distance;
      }
      return e;
    }
    const Eigen::Vector3d c = R.transpose() * (scene_.points_initial[atom_.index] - t);
    e.point_norm = c.norm();
    e.depth = c.z();
    if (atom_.kind == ConstraintKind::kDepth) {
      e.value = c.z();
      return e;
    }
    const std::optional<Eigen::Vector2d> pixel = CorrectedPixel(scene_, atom_.index, R, t, w);
    e.defined = pixel.has_value() && c.z() > 0.0;
    e.value = e.defined ? PixelValue(*pixel) : -atom_.reference;
    return e;
  }

  double PixelValue(const Eigen::Vector2d& pixel) const {
    if (atom_.kind == ConstraintKind::kDeadZone) return (pixel - Eigen::Vector2d(k_.cx, k_.cy)).norm();
    switch (atom_.side) {
      case ImageSide::kLeft:
        return pixel.x();
      case ImageSide::kRight:
        return (k_.width - 1.0) - pixel.x();
      case ImageSide::kTop:
        return pixel.y();
      case ImageSide::kBottom:
        return (k_.height - 1.0) - pixel.y();
    }
    return pixel.x();
  }

  void DerivativeBounds(const Interval& in, double h, double* L1, double* L2) const {
    const double omega = motion_.angular_velocity_camera_radps[in.step].norm();
    const double v = motion_.linear_velocity_initial_mps[in.step].norm();
    switch (atom_.kind) {
      case ConstraintKind::kWorkspace:
        *L1 = v;
        *L2 = omega * v;
        return;
      case ConstraintKind::kObstacle: {
        *L1 = v;
        const double distance = 0.5 * (in.a.distance + in.b.distance - v * h);
        if (distance > 0.0) *L2 = omega * v + v * v / distance;
        return;
      }
      default:
        FeatureBounds(in, h, omega, v, L1, L2);
    }
  }

  void FeatureBounds(const Interval& in, double h, double omega, double v, double* L1, double* L2) const {
    const double C = 0.5 * (in.a.point_norm + in.b.point_norm + v * h);
    const double D1 = omega * C + v;
    const double D2 = omega * D1;
    if (atom_.kind == ConstraintKind::kDepth) {
      *L1 = D1;
      *L2 = D2;
      return;
    }
    const double Z = 0.5 * (in.a.depth + in.b.depth - D1 * h);
    if (!(Z > 0.0)) return;  // the projection may not exist on the interval
    const Eigen::Vector2d correction_rate =
        (scene_.pixel_correction_desired[atom_.index] - scene_.pixel_correction_initial[atom_.index]).cwiseAbs() /
        duration_s_;
    const Eigen::Vector2d K(std::max(1.0, std::hypot(k_.fx, k_.skew)), std::max(1.0, k_.fy));
    const Eigen::Vector2d first = K * (C * D1 / (Z * Z)) + correction_rate;
    const Eigen::Vector2d second = K * (C * D2 / (Z * Z) + 2.0 * C * D1 * D1 / (Z * Z * Z));
    if (atom_.kind == ConstraintKind::kDeadZone) {
      *L1 = first.norm();
      return;
    }
    const int axis = atom_.side == ImageSide::kLeft || atom_.side == ImageSide::kRight ? 0 : 1;
    *L1 = first(axis);
    *L2 = second(axis);
  }

  static double ConeBound(double ga, double gb, double h, double L1) {
    if (!std::isfinite(L1)) return -kInfinity;
    if (std::abs(ga - gb) >= L1 * h) return std::min(ga, gb);
    return 0.5 * (ga + gb - L1 * h);
  }

  static double InterpolationBound(double ga, double gb, double h, double L2) {
    if (!std::isfinite(L2)) return -kInfinity;
    if (L2 <= 0.0 || h <= 0.0) return std::min(ga, gb);
    const double s = std::clamp(0.5 * h - (gb - ga) / (h * L2), 0.0, h);
    return ga + (gb - ga) * s / h - 0.5 * L2 * s * (h - s);
  }

  const SampledMotion& motion_;
  const PlanningScene& scene_;
  const ConstraintAtom& atom_;
  const CameraIntrinsics& k_;
  double duration_s_ = 1.0;
};

// Branch and bound of one atom over the whole motion.
AtomMinimum MinimumOverMotion(const SampledMotion& motion, const PlanningScene& scene, const ConstraintAtom& atom) {
  const AtomOnMotion f(motion, scene, atom);
  const int steps = StepCount(motion);
  std::vector<EndPoint> samples;
  samples.reserve(steps + 1);
  for (int k = 0; k <= steps; ++k) samples.push_back(f.AtSample(k));
  EndPoint best = samples[0];
  for (const EndPoint& e : samples)
    if (e.value < best.value) best = e;
  std::vector<Interval> stack;
  for (int k = steps - 1; k >= 0; --k) stack.push_back({k, samples[k], samples[k + 1], 0});
  const double resolution = kResolution * atom.reference;
  double lower = kInfinity;
  while (!stack.empty()) {
    const Interval in = stack.back();
    stack.pop_back();
    const double bound = f.LowerBound(in);
    const bool resolved = bound >= best.value - resolution && (bound >= atom.required || best.value < atom.required);
    if (resolved || in.depth >= kMaxDepth) {
      lower = std::min(lower, bound);
      continue;
    }
    const EndPoint middle = f.InStep(in.step, 0.5 * (in.a.time_s + in.b.time_s));
    if (middle.value < best.value) best = middle;
    stack.push_back({in.step, middle, in.b, in.depth + 1});
    stack.push_back({in.step, in.a, middle, in.depth + 1});
  }
  const double w = best.time_s / MotionDuration(motion);
  if (best.value < atom.required) return {best.value, w, best.value};
  // A bound that could not be resolved (an undefined projection) has none.
  return {best.value, w, std::isfinite(lower) ? std::min(lower, best.value) : -kInfinity};
}

}  // namespace

PathCertificate CertifySampledMotion(const SampledMotion& motion, const PlanningScene& scene,
                                     const std::vector<ConstraintAtom>& atoms) {
  VSPLAN_CHECK(StepCount(motion) >= 1);
  std::vector<AtomMinimum> minima;
  minima.reserve(atoms.size());
  for (const ConstraintAtom& atom : atoms) {
    VSPLAN_CHECK(!IsFeatureAtom(atom) || atom.kind == ConstraintKind::kDepth || scene.camera.xi() == 0.0);
    minima.push_back(MinimumOverMotion(motion, scene, atom));
  }
  return CertifyAtoms(atoms, minima);
}

}  // namespace vsplan
