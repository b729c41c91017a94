#include "atom_polynomials.h"

#include "vsplan/core/base/result.h"

namespace vsplan {

namespace {

using Poly = IntervalPolynomial;

Poly Constant(double value) { return Poly::Constant(Interval(value)); }

Poly Component(const std::vector<Eigen::Vector4d>& coefficients, int k) {
  std::vector<Interval> scalars;
  for (const Eigen::Vector4d& c : coefficients) scalars.emplace_back(c(k));
  return Poly(std::move(scalars));
}

Poly Component(const std::vector<Eigen::Vector3d>& coefficients, int k) {
  std::vector<Interval> scalars;
  for (const Eigen::Vector3d& c : coefficients) scalars.emplace_back(c(k));
  return Poly(std::move(scalars));
}

// p + q rho with rho^2 = S.
struct Surd {
  Poly p;
  Poly q;
};

Surd Times(const Surd& a, const Surd& b, const Poly& S) { return {a.p * b.p + a.q * b.q * S, a.p * b.q + a.q * b.p}; }

Surd Plus(const Surd& a, const Surd& b) { return {a.p + b.p, a.q + b.q}; }

SurdPolynomial ToSurdPolynomial(const Surd& f, const Poly& S, double xi) {
  if (xi == 0.0) return {f.p, Poly(), Poly(), false};
  return {f.p, f.q, S, true};
}

}  // namespace

AtomPolynomials::AtomPolynomials(const CameraPath& path, const PlanningScene& scene)
    : scene_(scene), features_(scene.points_initial.size()) {
  std::array<Poly, 4> r;
  for (int k = 0; k < 4; ++k) r[k] = Component(path.rotation_coefficients(), k);
  for (int k = 0; k < 3; ++k) t_[k] = Component(path.translation_coefficients(), k);
  const Poly aa = r[0] * r[0], bb = r[1] * r[1], cc = r[2] * r[2], dd = r[3] * r[3];
  const Poly ab = r[0] * r[1], ac = r[0] * r[2], ad = r[0] * r[3], bc = r[1] * r[2], bd = r[1] * r[3], cd = r[2] * r[3];
  const Interval two(2.0);
  E_ = {aa - bb - cc + dd, two * (ab - cd), two * (ac + bd), two * (ab + cd),  bb - aa - cc + dd,
        two * (bc - ad),   two * (ac - bd), two * (bc + ad), cc - aa - bb + dd};
  euler_norm_squared_ = aa + bb + cc + dd;
}

const AtomPolynomials::Feature& AtomPolynomials::FeatureOf(int index) {
  std::optional<Feature>& feature = features_[index];
  if (feature) return *feature;
  const Eigen::Vector3d& h = scene_.points_initial[index];
  std::array<Poly, 3> offset;
  for (int j = 0; j < 3; ++j) offset[j] = Constant(h(j)) - t_[j];
  Feature f;
  for (int i = 0; i < 3; ++i) f.c[i] = E_[i] * offset[0] + E_[3 + i] * offset[1] + E_[6 + i] * offset[2];
  f.S = f.c[0] * f.c[0] + f.c[1] * f.c[1] + f.c[2] * f.c[2];
  feature = std::move(f);
  return *feature;
}

Poly AtomPolynomials::Correction(int feature, int axis) const {
  const Interval a(scene_.pixel_correction_initial[feature](axis));
  const Interval b(scene_.pixel_correction_desired[feature](axis));
  return Poly({a, b - a});
}

std::optional<SurdPolynomial> AtomPolynomials::AtLevel(const ConstraintAtom& atom, double level) {
  const bool distance = atom.kind == ConstraintKind::kDeadZone || atom.kind == ConstraintKind::kObstacle;
  if (distance && level <= 0.0) return std::nullopt;
  switch (atom.kind) {
    case ConstraintKind::kDepth: {
      const Feature& f = FeatureOf(atom.index);
      return SurdPolynomial{f.c[2] - Interval(level) * euler_norm_squared_, Poly(), Poly(), false};
    }
    case ConstraintKind::kImage:
      return Image(atom, FeatureOf(atom.index), level);
    case ConstraintKind::kDeadZone:
      return DeadZone(atom, FeatureOf(atom.index), level);
    case ConstraintKind::kObstacle: {
      Poly distance_squared = Constant(0.0);
      for (int k = 0; k < 3; ++k) {
        const Poly d = t_[k] - Constant(atom.vector_initial(k));
        distance_squared = distance_squared + d * d;
      }
      return SurdPolynomial{distance_squared - Constant(level) * Constant(level), Poly(), Poly(), false};
    }
    case ConstraintKind::kWorkspace: {
      Poly signed_distance = Constant(0.0) - Constant(atom.offset_m) - Constant(level);
      for (int k = 0; k < 3; ++k) signed_distance = signed_distance + Interval(atom.vector_initial(k)) * t_[k];
      return SurdPolynomial{signed_distance, Poly(), Poly(), false};
    }
  }
  VSPLAN_CHECK(false);
  return std::nullopt;
}

SurdPolynomial AtomPolynomials::Image(const ConstraintAtom& atom, const Feature& f, double level) const {
  const CameraIntrinsics& k = scene_.camera.intrinsics();
  const bool horizontal = atom.side == ImageSide::kLeft || atom.side == ImageSide::kRight;
  const bool low_side = atom.side == ImageSide::kLeft || atom.side == ImageSide::kTop;
  const Interval s(low_side ? 1.0 : -1.0);
  const double beta = low_side ? 0.0 : (horizontal ? k.width - 1.0 : k.height - 1.0);
  const Poly N = horizontal ? Interval(k.fx) * f.c[0] + Interval(k.skew) * f.c[1] : Interval(k.fy) * f.c[1];
  const double principal = horizontal ? k.cx : k.cy;
  const Poly M =
      s * (Constant(principal) + Correction(atom.index, horizontal ? 0 : 1)) + Constant(beta) - Constant(level);
  return ToSurdPolynomial({s * N + M * f.c[2], Interval(k.xi) * M}, f.S, k.xi);
}

SurdPolynomial AtomPolynomials::DeadZone(const ConstraintAtom& atom, const Feature& f, double level) const {
  const CameraIntrinsics& k = scene_.camera.intrinsics();
  const Surd D{f.c[2], Constant(k.xi)};
  const std::array<Poly, 2> N = {Interval(k.fx) * f.c[0] + Interval(k.skew) * f.c[1], Interval(k.fy) * f.c[1]};
  const Surd minus_level_squared{Constant(-level) * Constant(level), Poly()};
  Surd sum = Times(minus_level_squared, Times(D, D, f.S), f.S);
  for (int axis = 0; axis < 2; ++axis) {
    const Poly L = Correction(atom.index, axis);
    const Surd offset = Plus({N[axis], Poly()}, {L * D.p, L * D.q});  // N + L D
    sum = Plus(sum, Times(offset, offset, f.S));
  }
  return ToSurdPolynomial(sum, f.S, k.xi);
}

}  // namespace vsplan
