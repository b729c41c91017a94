// Fuzz test of the certificate: on random paths of every lens family, every
// certified lower bound (AtomMinima) against dense long-double sampling of
// the same atom, computed here from the path's coefficients with this file's
// own geometry (unit quaternion rotation, the unified projection of
// Shen–Chesi (2), the correction of Chesi (28)).
//
// The trials are drawn to hit the configurations where a certificate built
// from candidate roots goes wrong: square pixels with zero skew and zero
// corrections (the derivative's numerator then has a common factor, so a
// squared candidate polynomial has only double roots), planar motion with the
// feature at camera height (c_y = 0 identically), features that cross the
// optical axis (dead zone) and depth that touches zero (the pixel is
// unbounded there).
//
// A miss is a sampled value below the certified lower bound by more than
// kSamplingAllowance (1 + |value|): the rounding of the long-double sampling
// itself (64-bit significand, a few dozen operations) is below 1e-16 of the
// value, so any miss is a wrong bound, not noise.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "vsplan/core/certify/constraint_atoms.h"
#include "vsplan/core/geometry/rotation.h"

namespace vsplan {
namespace {

using Real = long double;
using Vector3r = Eigen::Matrix<Real, 3, 1>;
using Matrix3r = Eigen::Matrix<Real, 3, 3>;

constexpr int kTrialsPerFamily = 10000;
constexpr int kSamples = 1000;
constexpr Real kSamplingAllowance = 1e-13L;
constexpr Real kUndefined = -std::numeric_limits<Real>::infinity();

enum class LensFamily { kPinhole, kUnifiedBelowOne, kUnifiedOne, kUnifiedAboveOne };

std::string FamilyName(LensFamily family) {
  switch (family) {
    case LensFamily::kPinhole:
      return "pinhole";
    case LensFamily::kUnifiedBelowOne:
      return "xi_in_0_1";
    case LensFamily::kUnifiedOne:
      return "xi_1";
    case LensFamily::kUnifiedAboveOne:
      return "xi_above_1";
  }
  return "?";
}

// The pose at w from the path's own coefficients: r(w) by Horner, R the
// rotation of the unit quaternion r / |r| (Chesi (17) without E).
struct PoseAtW {
  Matrix3r R;
  Vector3r t;
};

PoseAtW PoseOf(const CameraPath& path, Real w) {
  Eigen::Matrix<Real, 4, 1> r = Eigen::Matrix<Real, 4, 1>::Zero();
  const auto& rc = path.rotation_coefficients();
  for (auto it = rc.rbegin(); it != rc.rend(); ++it) r = r * w + it->cast<Real>();
  Vector3r t = Vector3r::Zero();
  const auto& tc = path.translation_coefficients();
  for (auto it = tc.rbegin(); it != tc.rend(); ++it) t = t * w + it->cast<Real>();
  r /= r.norm();
  const Vector3r v = r.head<3>();
  const Real s = r(3);
  Matrix3r V;
  V << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return {Matrix3r::Identity() + 2 * s * V + 2 * V * V, t};
}

// The atom's value at a pose in long double; kUndefined for a feature atom
// where the point is not in front of the camera (its pixel is undefined or
// unbounded there).
Real ReferenceValue(const PoseAtW& pose, const PlanningScene& scene, const ConstraintAtom& atom, Real w) {
  if (atom.kind == ConstraintKind::kObstacle) return (pose.t - atom.vector_initial.cast<Real>()).norm();
  if (atom.kind == ConstraintKind::kWorkspace) return atom.vector_initial.cast<Real>().dot(pose.t) - atom.offset_m;
  const Vector3r p = pose.R.transpose() * (scene.points_initial[atom.index].cast<Real>() - pose.t);
  if (atom.kind == ConstraintKind::kDepth) return p.z();
  if (!(p.z() > 0)) return kUndefined;
  const CameraIntrinsics& k = scene.camera.intrinsics();
  const Real denominator = p.z() + Real(k.xi) * p.norm();
  const Real x = p.x() / denominator, y = p.y() / denominator;
  const Eigen::Vector2d& a = scene.pixel_correction_initial[atom.index];
  const Eigen::Vector2d& b = scene.pixel_correction_desired[atom.index];
  const Real du = Real(k.fx) * x + Real(k.skew) * y + (1 - w) * a.x() + w * b.x();
  const Real dv = Real(k.fy) * y + (1 - w) * a.y() + w * b.y();
  if (atom.kind == ConstraintKind::kDeadZone) return std::sqrt(du * du + dv * dv);
  switch (atom.side) {
    case ImageSide::kLeft:
      return Real(k.cx) + du;
    case ImageSide::kRight:
      return (Real(k.width) - 1) - (Real(k.cx) + du);
    case ImageSide::kTop:
      return Real(k.cy) + dv;
    case ImageSide::kBottom:
      return (Real(k.height) - 1) - (Real(k.cy) + dv);
  }
  return 0;
}

// min over [0, 1] of every atom: kSamples + 1 uniform samples, then
// golden-section search in the bracket of each of the two lowest local minima
// of the samples.
std::vector<Real> SampledMinima(const CameraPath& path, const PlanningScene& scene,
                                const std::vector<ConstraintAtom>& atoms) {
  std::vector<std::vector<Real>> values(atoms.size(), std::vector<Real>(kSamples + 1));
  for (int i = 0; i <= kSamples; ++i) {
    const Real w = Real(i) / kSamples;
    const PoseAtW pose = PoseOf(path, w);
    for (size_t a = 0; a < atoms.size(); ++a) values[a][i] = ReferenceValue(pose, scene, atoms[a], w);
  }
  std::vector<Real> minima;
  for (size_t a = 0; a < atoms.size(); ++a) {
    const std::vector<Real>& v = values[a];
    Real best = *std::min_element(v.begin(), v.end());
    std::vector<int> local;
    for (int i = 1; i < kSamples; ++i)
      if (v[i] <= v[i - 1] && v[i] <= v[i + 1]) local.push_back(i);
    std::sort(local.begin(), local.end(), [&](int x, int y) { return v[x] < v[y]; });
    const auto at = [&](Real w) { return ReferenceValue(PoseOf(path, w), scene, atoms[a], w); };
    const Real golden = (std::sqrt(Real(5)) - 1) / 2;
    for (size_t n = 0; n < std::min<size_t>(2, local.size()) && best != kUndefined; ++n) {
      Real lo = Real(local[n] - 1) / kSamples, hi = Real(local[n] + 1) / kSamples;
      for (int step = 0; step < 60; ++step) {
        const Real x1 = hi - golden * (hi - lo), x2 = lo + golden * (hi - lo);
        const Real f1 = at(x1), f2 = at(x2);
        best = std::min({best, f1, f2});
        if (f1 < f2) {
          hi = x2;
        } else {
          lo = x1;
        }
      }
    }
    minima.push_back(best);
  }
  return minima;
}

// One random trial: a camera of the family, a path, one feature, an obstacle
// and a half-space.
struct Trial {
  PlanningScene scene;
  PlanConstraints constraints;
  CameraPath path{Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 1, 1};
};

class TrialGenerator {
 public:
  TrialGenerator(LensFamily family, uint64_t seed) : family_(family), rng_(seed) {}

  Trial Next() {
    Trial trial;
    trial.scene.camera = UnifiedCamera(RandomIntrinsics());
    trial.scene.metric = true;
    trial.scene.depth_scale = 1.0;
    const bool planar = Chance(1.0 / 3.0);
    const bool depth_touches_zero = Chance(0.1);
    trial.path = depth_touches_zero ? DepthTouchingZeroPath() : RandomPath(planar);
    trial.scene.R_initial_desired = trial.path.R_initial_camera(1.0);
    trial.scene.t_initial_desired = trial.path.t_initial_camera(1.0);
    trial.scene.points_initial = {RandomFeature(trial.path, planar)};
    AddCorrections(&trial.scene);
    trial.constraints.obstacles = {{trial.path.t_initial_camera(Uniform(0, 1)) + 0.1 * RandomVector(), 0.05}};
    trial.constraints.workspace = {{RandomVector().normalized(), Uniform(-1, 0)}};
    return trial;
  }

 private:
  bool Chance(double p) { return std::uniform_real_distribution<double>(0, 1)(rng_) < p; }
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  Eigen::Vector3d RandomVector() { return Eigen::Vector3d(Uniform(-1, 1), Uniform(-1, 1), Uniform(-1, 1)); }

  CameraIntrinsics RandomIntrinsics() {
    CameraIntrinsics k;
    k.width = 640;
    k.height = 480;
    k.fx = Uniform(250, 600);
    const bool square = Chance(0.5);
    k.fy = square ? k.fx : k.fx * Uniform(0.9, 1.1);
    k.skew = square || Chance(0.5) ? 0.0 : Uniform(-1, 1);
    k.cx = Chance(0.5) ? 320.0 : Uniform(300, 340);
    k.cy = Chance(0.5) ? 240.0 : Uniform(220, 260);
    switch (family_) {
      case LensFamily::kPinhole:
        k.xi = 0.0;
        break;
      case LensFamily::kUnifiedBelowOne:
        k.xi = Uniform(0.2, 0.95);
        break;
      case LensFamily::kUnifiedOne:
        k.xi = 1.0;
        break;
      case LensFamily::kUnifiedAboveOne:
        k.xi = Uniform(1.05, 1.4);
        break;
    }
    k.dead_zone_radius_px = Chance(0.5) ? Uniform(10, 40) : 0.0;
    return k;
  }

  // Degrees 1..2; planar: rotation about the y axis and translation in the
  // x-z plane only.
  CameraPath RandomPath(bool planar) {
    const int sigma = Chance(0.5) ? 1 : 2, tau = Chance(0.5) ? 1 : 2;
    const double angle = Uniform(-1.0, 1.0);
    const Eigen::Vector3d axis = planar ? Eigen::Vector3d::UnitY() : RandomVector().normalized();
    Eigen::Vector3d t_end = 0.5 * RandomVector();
    if (planar) t_end.y() = 0.0;
    Eigen::VectorXd x(CameraPath::FreeCoefficientCount(sigma, tau));
    for (int i = 0; i < x.size(); ++i) x(i) = Uniform(-0.5, 0.5);
    if (planar) {
      for (int i = 0; i < sigma - 1; ++i) x(4 * i) = x(4 * i + 2) = 0.0;
      for (int j = 0; j < tau - 1; ++j) x(4 * (sigma - 1) + 3 * j + 1) = 0.0;
    }
    return CameraPath::FromFreeCoefficients(ExpSO3(angle * axis), t_end, sigma, tau, x);
  }

  // Identity rotation and c_z(w) = k (w - w*)^2 for a feature at height 0:
  // t_z(w) = k (2 w w* - w^2), depth k w*^2 at the start.
  CameraPath DepthTouchingZeroPath() {
    const double w_star = Uniform(0.2, 0.8), k = Uniform(1.0, 3.0);
    touching_depth_ = k * w_star * w_star;
    Eigen::VectorXd x(3);
    x << Uniform(-0.3, 0.3), 0.0, 2.0 * k * w_star;
    const Eigen::Vector3d t_end(Uniform(-0.3, 0.3), 0.0, k * (2.0 * w_star - 1.0));
    return CameraPath::FromFreeCoefficients(Eigen::Matrix3d::Identity(), t_end, 1, 2, x);
  }

  // In front of the camera at the start; a third of the time on (or within a
  // few thousandths of) the optical axis at some w* of the path.
  Eigen::Vector3d RandomFeature(const CameraPath& path, bool planar) {
    if (touching_depth_ > 0.0) {
      const Eigen::Vector3d h(Uniform(-0.3, 0.3), 0.0, touching_depth_);
      touching_depth_ = 0.0;
      return h;
    }
    if (Chance(1.0 / 3.0)) {
      const double w_star = Uniform(0.05, 0.95), depth = Uniform(0.8, 2.0);
      Eigen::Vector3d offset(Chance(0.5) ? 0.0 : Uniform(-3e-3, 3e-3), Chance(0.5) ? 0.0 : Uniform(-3e-3, 3e-3), 1.0);
      if (planar) offset.y() = 0.0;
      Eigen::Vector3d h = path.t_initial_camera(w_star) + path.R_initial_camera(w_star) * (depth * offset);
      if (planar) h.y() = 0.0;
      return h;
    }
    return Eigen::Vector3d(Uniform(-0.4, 0.4), planar ? 0.0 : Uniform(-0.3, 0.3), Uniform(0.8, 2.0));
  }

  // Zero, tiny (1e-6 px) or ordinary (3 px) Chesi (28) corrections.
  void AddCorrections(PlanningScene* scene) {
    const double size = Chance(0.5) ? 0.0 : (Chance(0.3) ? 1e-6 : 3.0);
    scene->pixel_correction_initial = {size * Eigen::Vector2d(Uniform(-1, 1), Uniform(-1, 1))};
    scene->pixel_correction_desired = {size * Eigen::Vector2d(Uniform(-1, 1), Uniform(-1, 1))};
    scene->correspondence_index = {0};
  }

  LensFamily family_;
  std::mt19937_64 rng_;
  double touching_depth_ = 0.0;
};

size_t DepthAtomIndex(const std::vector<ConstraintAtom>& atoms, const ConstraintAtom& feature_atom) {
  for (size_t a = 0; a < atoms.size(); ++a)
    if (atoms[a].kind == ConstraintKind::kDepth && atoms[a].index == feature_atom.index) return a;
  return 0;
}

class CertificateFuzz : public ::testing::TestWithParam<LensFamily> {};

TEST_P(CertificateFuzz, NoSampledValueBelowACertifiedLowerBound) {
  TrialGenerator generator(GetParam(), 20261217 + static_cast<uint64_t>(GetParam()));
  int misses = 0, interior_misses = 0, atoms_checked = 0, undefined = 0, gap_exceeded = 0, unbounded_in_front = 0;
  double certify_seconds = 0.0;
  std::string first_miss;
  for (int trial = 0; trial < kTrialsPerFamily; ++trial) {
    const Trial t = generator.Next();
    const std::vector<ConstraintAtom> atoms = BuildConstraintAtoms(t.scene, t.constraints);
    const auto start = std::chrono::steady_clock::now();
    const std::vector<AtomMinimum> minima = AtomMinima(t.path, t.scene, atoms);
    certify_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(minima.size(), atoms.size());
    const std::vector<Real> sampled_minima = SampledMinima(t.path, t.scene, atoms);
    for (size_t a = 0; a < atoms.size(); ++a) {
      ++atoms_checked;
      const AtomMinimum& m = minima[a];
      ASSERT_LE(m.lower_bound, m.value) << "trial " << trial << " atom " << a;
      const Real sampled = sampled_minima[a];
      // (the level value - gap is rounded: a few ulps of the value on top)
      if (std::isfinite(m.lower_bound) &&
          m.value - m.lower_bound > CertificateGap(atoms[a], m.value) + 1e-15 * std::abs(m.value))
        ++gap_exceeded;
      // A feature that stays a millimetre in front of the camera has bounded
      // pixels: its image and dead-zone atoms must get a finite bound.
      const bool pixel_atom = atoms[a].kind == ConstraintKind::kImage || atoms[a].kind == ConstraintKind::kDeadZone;
      if (pixel_atom && !std::isfinite(m.lower_bound) && sampled_minima[DepthAtomIndex(atoms, atoms[a])] > 1e-3L)
        ++unbounded_in_front;
      if (sampled == kUndefined) ++undefined;
      const Real allowance = kSamplingAllowance * (1 + std::abs(sampled == kUndefined ? 0 : sampled));
      if (!(sampled < Real(m.lower_bound) - allowance)) continue;
      ++misses;
      if (m.w > 0.0 && m.w < 1.0 && sampled != kUndefined) ++interior_misses;
      if (first_miss.empty())
        first_miss = "trial " + std::to_string(trial) + " atom " + std::to_string(a) + " (" +
                     std::string(ConstraintKindName(atoms[a].kind)) + "): lower bound " +
                     std::to_string(m.lower_bound) + " at w " + std::to_string(m.w) + ", sampled " +
                     std::to_string(static_cast<double>(sampled));
    }
  }
  RecordProperty("trials", kTrialsPerFamily);
  RecordProperty("atoms", atoms_checked);
  RecordProperty("misses", misses);
  RecordProperty("gap_exceeded", gap_exceeded);
  RecordProperty("certification_seconds", std::to_string(certify_seconds));
  std::printf(
      "certificate fuzz %s: %d trials, %d atoms (%d undefined somewhere), %d misses (%d interior), "
      "%d gaps exceeded, %d unbounded in front, certification %.3f s\n",
      FamilyName(GetParam()).c_str(), kTrialsPerFamily, atoms_checked, undefined, misses, interior_misses, gap_exceeded,
      unbounded_in_front, certify_seconds);
  EXPECT_EQ(misses, 0) << "first: " << first_miss;
  EXPECT_EQ(gap_exceeded, 0);
  EXPECT_EQ(unbounded_in_front, 0);
}

// The interval branch and bound alone (the proofs' fallback) on a tenth of
// the trials: its bounds too are never undercut, and each method's bound lies
// below the other's value.
TEST_P(CertificateFuzz, IntervalBranchAndBoundAgreesWithTheBernsteinProofs) {
  TrialGenerator generator(GetParam(), 4242 + static_cast<uint64_t>(GetParam()));
  int misses = 0, crossed = 0, atoms_checked = 0;
  for (int trial = 0; trial < kTrialsPerFamily / 10; ++trial) {
    const Trial t = generator.Next();
    const std::vector<ConstraintAtom> atoms = BuildConstraintAtoms(t.scene, t.constraints);
    const std::vector<AtomMinimum> proof = AtomMinima(t.path, t.scene, atoms);
    const std::vector<AtomMinimum> boxes =
        AtomMinima(t.path, t.scene, atoms, MinimumProofMethod::kIntervalBranchAndBound);
    const std::vector<Real> sampled = SampledMinima(t.path, t.scene, atoms);
    for (size_t a = 0; a < atoms.size(); ++a) {
      ++atoms_checked;
      const Real allowance = kSamplingAllowance * (1 + std::abs(sampled[a] == kUndefined ? 0 : sampled[a]));
      if (sampled[a] < Real(boxes[a].lower_bound) - allowance) ++misses;
      if (boxes[a].lower_bound > proof[a].value || proof[a].lower_bound > boxes[a].value) ++crossed;
    }
  }
  std::printf("interval branch and bound %s: %d atoms, %d misses, %d crossed bounds\n", FamilyName(GetParam()).c_str(),
              atoms_checked, misses, crossed);
  EXPECT_EQ(misses, 0);
  EXPECT_EQ(crossed, 0);
}

INSTANTIATE_TEST_SUITE_P(Lenses, CertificateFuzz,
                         ::testing::Values(LensFamily::kPinhole, LensFamily::kUnifiedBelowOne, LensFamily::kUnifiedOne,
                                           LensFamily::kUnifiedAboveOne),
                         [](const ::testing::TestParamInfo<LensFamily>& info) { return FamilyName(info.param); });

}  // namespace
}  // namespace vsplan
