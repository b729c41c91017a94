#pragma once
// The constraint atoms of constraint_atoms.h as functions of the path
// parameter w alone, for any scalar type T:
//   double          the value g(w);
//   Dual<double>    g(w) and g'(w) (dual.h);
//   Interval        an enclosure of g over an interval of w (interval.h);
//   Dual<Interval>  enclosures of g and g' over an interval of w (or at a point);
//   Dual2<Interval> enclosures of g, g' and g'' over an interval of w.
// One formula serves all four, so the enclosures the certificate proves its
// bounds with are of the very function whose values it reports.
//
// Everything is computed from the path's own coefficients (Horner's rule on
// r(w) and t(w), camera_path.h), the scene's points, intrinsics and Chesi (28)
// corrections, and the atoms' requirements: no intermediate polynomial is
// formed, so no rounding escapes the interval arithmetic.
//
// Formulas (camera_path.h, camera.h): c = E(r)^T (h - t) = |r|^2 p, with p the
// point in the camera frame; depth = c_z / |r|^2 = p_z; D = c_z + xi |c|; the
// corrected pixel offsets from (cx, cy) are
//   du = (fx c_x + skew c_y) / D + (1 - w) a_u + w b_u,
//   dv = fy c_y / D + (1 - w) a_v + w b_v
// (Shen–Chesi (2) with Chesi (28)); the image atoms are cx + du,
// (width - 1) - (cx + du), cy + dv, (height - 1) - (cy + dv); the dead zone
// atom is |(du, dv)|; obstacle |t - center|; workspace n^T t - offset.
//
// Image and dead-zone atoms are defined only where the point is certainly in
// front of the camera (depth > 0, which implies D > 0 for every xi >= 0);
// elsewhere they take Undefined<T>: -reference for a value (the sentinel of
// EvaluateAtoms), the whole line for an enclosure.

#include <array>
#include <vector>

#include "dual.h"
#include "interval.h"
#include "vsplan/core/certify/constraint_atoms.h"
#include "vsplan/core/path/camera_path.h"
#include "vsplan/core/scene/planning_scene.h"

namespace vsplan {

template <class T>
T Undefined(double reference);
template <>
inline double Undefined<double>(double reference) {
  return -reference;
}
template <>
inline Interval Undefined<Interval>(double) {
  return Interval::Entire();
}
template <>
inline Dual<double> Undefined<Dual<double>>(double reference) {
  return Dual<double>(-reference);
}
template <>
inline Dual<Interval> Undefined<Dual<Interval>>(double) {
  return {Interval::Entire(), Interval::Entire()};
}
template <>
inline Dual2<Interval> Undefined<Dual2<Interval>>(double) {
  return {Interval::Entire(), Interval::Entire(), Interval::Entire()};
}

// The pose quantities of the path at w.
template <class T>
class PathAt {
 public:
  PathAt(const CameraPath& path, const T& w) : w_(w) {
    std::array<T, 4> r;
    for (int k = 0; k < 4; ++k) r[k] = Horner(path.rotation_coefficients(), k);
    for (int k = 0; k < 3; ++k) t_[k] = Horner(path.translation_coefficients(), k);
    const T aa = Square(r[0]), bb = Square(r[1]), cc = Square(r[2]), dd = Square(r[3]);
    const T ab = r[0] * r[1], ac = r[0] * r[2], ad = r[0] * r[3], bc = r[1] * r[2], bd = r[1] * r[3], cd = r[2] * r[3];
    // E(r) of Chesi (18), row-major.
    E_ = {aa - bb - cc + dd,  T(2.0) * (ab - cd), T(2.0) * (ac + bd), T(2.0) * (ab + cd), bb - aa - cc + dd,
          T(2.0) * (bc - ad), T(2.0) * (ac - bd), T(2.0) * (bc + ad), cc - aa - bb + dd};
    norm_squared_ = aa + bb + cc + dd;
  }

  const T& w() const { return w_; }
  const std::array<T, 3>& t() const { return t_; }
  const T& norm_squared() const { return norm_squared_; }  // |r|^2
  // c = E(r)^T (h - t): |r|^2 times the point in the camera frame.
  std::array<T, 3> ScaledPoint(const Eigen::Vector3d& h_initial) const {
    const std::array<T, 3> offset = {T(h_initial(0)) - t_[0], T(h_initial(1)) - t_[1], T(h_initial(2)) - t_[2]};
    std::array<T, 3> c;
    for (int i = 0; i < 3; ++i) c[i] = E_[i] * offset[0] + E_[3 + i] * offset[1] + E_[6 + i] * offset[2];
    return c;
  }

 private:
  template <class Vector>
  T Horner(const std::vector<Vector>& coefficients, int component) const {
    T value(coefficients.back()(component));
    for (size_t i = coefficients.size() - 1; i-- > 0;) value = value * w_ + T(coefficients[i](component));
    return value;
  }

  T w_;
  std::array<T, 3> t_;
  std::array<T, 9> E_;
  T norm_squared_;
};

// One feature at w: its depth and, where it is certainly in front of the
// camera, its corrected pixel offsets from the principal point.
template <class T>
struct FeatureAt {
  T depth{0.0};
  bool in_front = false;
  T du{0.0};
  T dv{0.0};
};

template <class T>
FeatureAt<T> EvaluateFeature(const PathAt<T>& at, const PlanningScene& scene, int feature) {
  const CameraIntrinsics& k = scene.camera.intrinsics();
  const std::array<T, 3> c = at.ScaledPoint(scene.points_initial[feature]);
  FeatureAt<T> f;
  f.depth = c[2] / at.norm_squared();
  f.in_front = CertainlyPositive(f.depth);
  if (!f.in_front) return f;
  const T D = k.xi == 0.0 ? c[2] : c[2] + T(k.xi) * Sqrt(Square(c[0]) + Square(c[1]) + Square(c[2]));
  const Eigen::Vector2d& a = scene.pixel_correction_initial[feature];
  const Eigen::Vector2d& b = scene.pixel_correction_desired[feature];
  const T one_minus_w = T(1.0) - at.w();
  f.du = (T(k.fx) * c[0] + T(k.skew) * c[1]) / D + one_minus_w * T(a.x()) + at.w() * T(b.x());
  f.dv = T(k.fy) * c[1] / D + one_minus_w * T(a.y()) + at.w() * T(b.y());
  return f;
}

template <class T>
T FeatureAtomValue(const ConstraintAtom& atom, const FeatureAt<T>& f, const CameraIntrinsics& k) {
  if (atom.kind == ConstraintKind::kDepth) return f.depth;
  if (!f.in_front) return Undefined<T>(atom.reference);
  if (atom.kind == ConstraintKind::kDeadZone) return Sqrt(Square(f.du) + Square(f.dv));
  switch (atom.side) {
    case ImageSide::kLeft:
      return T(k.cx) + f.du;
    case ImageSide::kRight:
      return (T(k.width - 1.0) - T(k.cx)) - f.du;
    case ImageSide::kTop:
      return T(k.cy) + f.dv;
    case ImageSide::kBottom:
      return (T(k.height - 1.0) - T(k.cy)) - f.dv;
  }
  return Undefined<T>(atom.reference);
}

template <class T>
T TranslationAtomValue(const ConstraintAtom& atom, const PathAt<T>& at) {
  const std::array<T, 3>& t = at.t();
  const Eigen::Vector3d& v = atom.vector_initial;
  if (atom.kind == ConstraintKind::kWorkspace)
    return T(v(0)) * t[0] + T(v(1)) * t[1] + T(v(2)) * t[2] - T(atom.offset_m);
  return Sqrt(Square(t[0] - T(v(0))) + Square(t[1] - T(v(1))) + Square(t[2] - T(v(2))));
}

// The values of atoms[which[i]] at w into values[i]; the features are
// evaluated once per run of atoms of the same feature (BuildConstraintAtoms
// keeps them together).
template <class T>
void EvaluateAtomsAt(const CameraPath& path, const PlanningScene& scene, const std::vector<ConstraintAtom>& atoms,
                     const std::vector<int>& which, const T& w, std::vector<T>* values) {
  const PathAt<T> at(path, w);
  values->resize(which.size());
  int cached = -1;
  FeatureAt<T> feature;
  for (size_t i = 0; i < which.size(); ++i) {
    const ConstraintAtom& atom = atoms[which[i]];
    if (!IsFeatureAtom(atom)) {
      (*values)[i] = TranslationAtomValue(atom, at);
      continue;
    }
    if (atom.index != cached) {
      cached = atom.index;
      feature = EvaluateFeature(at, scene, atom.index);
    }
    (*values)[i] = FeatureAtomValue(atom, feature, scene.camera.intrinsics());
  }
}

}  // namespace vsplan
