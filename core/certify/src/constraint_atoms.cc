#include "vsplan/core/certify/constraint_atoms.h"

#include <algorithm>
#include <cmath>

#include "interval_minimum.h"
#include "vsplan/core/base/result.h"

namespace vsplan {

namespace {

// ---------------------------------------------------------------------------
// Atom construction.

double HalfImageSidePx(const UnifiedCamera& camera) {
  return 0.5 * std::min(camera.intrinsics().width, camera.intrinsics().height);
}

void AddFeatureAtoms(const PlanningScene& scene, const PlanConstraints& constraints, int feature,
                     std::vector<ConstraintAtom>* atoms) {
  const double image_reference = HalfImageSidePx(scene.camera);
  for (ImageSide side : {ImageSide::kLeft, ImageSide::kRight, ImageSide::kTop, ImageSide::kBottom})
    atoms->push_back({ConstraintKind::kImage, feature, side, constraints.image_margin_px, image_reference});
  atoms->push_back(
      {ConstraintKind::kDepth, feature, ImageSide::kLeft, constraints.min_depth_m.value_or(0.0), scene.depth_scale});
  const double dead_zone = scene.camera.intrinsics().dead_zone_radius_px;
  if (dead_zone > 0.0) atoms->push_back({ConstraintKind::kDeadZone, feature, ImageSide::kLeft, dead_zone, dead_zone});
}

// ---------------------------------------------------------------------------
// Pointwise values and derivatives.

// The image coordinate an image atom bounds, its sign and its bound:
// value = sign (pixel(axis) - bound).
struct SideGeometry {
  int axis;
  double sign;
  double bound;
};

SideGeometry GeometryOf(ImageSide side, const CameraIntrinsics& k) {
  switch (side) {
    case ImageSide::kLeft:
      return {0, 1.0, 0.0};
    case ImageSide::kRight:
      return {0, -1.0, k.width - 1.0};
    case ImageSide::kTop:
      return {1, 1.0, 0.0};
    case ImageSide::kBottom:
      return {1, -1.0, k.height - 1.0};
  }
  return {0, 1.0, 0.0};
}

Eigen::Vector2d Correction(const PlanningScene& scene, int feature, double w) {
  return (1.0 - w) * scene.pixel_correction_initial[feature] + w * scene.pixel_correction_desired[feature];
}

// The pose at w and the derivatives of c(w) = E(r)^T (h - t) with respect to
// the free coefficients x (camera_path.h): for rotation coefficient i and
// component a, d c / d x = phi_i(w) (dE/dr_a)^T (h - t); for translation
// coefficient j and component b, d c / d x = -phi_j(w) E^T e_b.
class PathPoint {
 public:
  PathPoint(const CameraPath& path, double w) : path_(path), w_(w) {
    r_ = path.EulerParameters(w);
    t_ = path.t_initial_camera(w);
    E_ = EulerMatrix(r_);
    for (int a = 0; a < 4; ++a) {
      const Eigen::Vector4d e = Eigen::Vector4d::Unit(a);
      dE_[a] = 0.5 * (EulerMatrix(r_ + e) - EulerMatrix(r_ - e));  // exact: E is a quadratic form
    }
  }

  const Eigen::Vector3d& t() const { return t_; }
  double NormSquared() const { return r_.squaredNorm(); }
  Eigen::Vector3d ScaledPoint(const Eigen::Vector3d& h) const { return E_.transpose() * (h - t_); }

  // d c / d x, 3 x FreeCoefficientCount.
  Eigen::MatrixXd ScaledPointJacobian(const Eigen::Vector3d& h) const {
    Eigen::MatrixXd J(3, path_.FreeCoefficientCount());
    const int sigma = path_.rotation_degree();
    const Eigen::Vector3d offset = h - t_;
    for (int i = 1; i < sigma; ++i) {
      const double phi = CameraPath::FreeCoefficientWeight(i, sigma, w_);
      for (int a = 0; a < 4; ++a) J.col(4 * (i - 1) + a) = phi * dE_[a].transpose() * offset;
    }
    for (int j = 1; j < path_.translation_degree(); ++j)
      J.middleCols<3>(4 * (sigma - 1) + 3 * (j - 1)) = -TranslationWeight(j) * E_.transpose();
    return J;
  }

  // d |r|^2 / d x (row).
  Eigen::RowVectorXd NormSquaredGradient() const {
    Eigen::RowVectorXd g = Eigen::RowVectorXd::Zero(path_.FreeCoefficientCount());
    const int sigma = path_.rotation_degree();
    for (int i = 1; i < sigma; ++i)
      g.segment<4>(4 * (i - 1)) = 2.0 * CameraPath::FreeCoefficientWeight(i, sigma, w_) * r_.transpose();
    return g;
  }

  // d t / d x restricted to the translation block: t depends on x_j as phi_j I.
  Eigen::MatrixXd TranslationJacobian() const {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, path_.FreeCoefficientCount());
    const int offset = 4 * (path_.rotation_degree() - 1);
    for (int j = 1; j < path_.translation_degree(); ++j)
      J.middleCols<3>(offset + 3 * (j - 1)) = TranslationWeight(j) * Eigen::Matrix3d::Identity();
    return J;
  }

 private:
  double TranslationWeight(int j) const { return CameraPath::FreeCoefficientWeight(j, path_.translation_degree(), w_); }

  const CameraPath& path_;
  double w_;
  Eigen::Vector4d r_;
  Eigen::Vector3d t_;
  Eigen::Matrix3d E_;
  std::array<Eigen::Matrix3d, 4> dE_;
};

// Pixel (with correction) and its derivative with respect to the scaled point c.
struct FeaturePixel {
  Eigen::Vector2d pixel;
  Eigen::Matrix<double, 2, 3> d_pixel_d_c;
};

std::optional<FeaturePixel> PixelOf(const PlanningScene& scene, int feature, const Eigen::Vector3d& c, double w) {
  FeaturePixel result;
  // The projection is invariant to the positive scale |r|^2 of c.
  const std::optional<Eigen::Vector2d> pixel = scene.camera.Project(c, &result.d_pixel_d_c);
  if (!pixel) return std::nullopt;
  result.pixel = *pixel + Correction(scene, feature, w);
  return result;
}

// value and d value / d c of one feature atom.
double FeatureAtomValue(const ConstraintAtom& atom, const PlanningScene& scene, const FeaturePixel& pixel,
                        const Eigen::Vector3d& c, double norm_squared, Eigen::RowVector3d* d_value_d_c,
                        double* d_value_d_norm_squared) {
  const CameraIntrinsics& k = scene.camera.intrinsics();
  *d_value_d_norm_squared = 0.0;
  switch (atom.kind) {
    case ConstraintKind::kImage: {
      const SideGeometry g = GeometryOf(atom.side, k);
      *d_value_d_c = g.sign * pixel.d_pixel_d_c.row(g.axis);
      return g.sign * (pixel.pixel(g.axis) - g.bound);
    }
    case ConstraintKind::kDepth:
      *d_value_d_c = Eigen::RowVector3d(0.0, 0.0, 1.0 / norm_squared);
      *d_value_d_norm_squared = -c.z() / (norm_squared * norm_squared);
      return c.z() / norm_squared;
    case ConstraintKind::kDeadZone: {
      const Eigen::Vector2d offset = pixel.pixel - Eigen::Vector2d(k.cx, k.cy);
      const double distance = offset.norm();
      *d_value_d_c = distance > 0.0 ? Eigen::RowVector3d(offset.transpose() * pixel.d_pixel_d_c / distance)
                                    : Eigen::RowVector3d::Zero();
      return distance;
    }
    default:
      VSPLAN_CHECK(false);
  }
  return 0.0;
}

// value and d value / d t of an obstacle or workspace atom.
double TranslationAtomValue(const ConstraintAtom& atom, const Eigen::Vector3d& t, Eigen::RowVector3d* d_value_d_t) {
  if (atom.kind == ConstraintKind::kWorkspace) {
    *d_value_d_t = atom.vector_initial.transpose();
    return atom.vector_initial.dot(t) - atom.offset_m;
  }
  VSPLAN_CHECK(atom.kind == ConstraintKind::kObstacle);
  const Eigen::Vector3d offset = t - atom.vector_initial;
  const double distance = offset.norm();
  *d_value_d_t = distance > 0.0 ? Eigen::RowVector3d(offset.transpose() / distance) : Eigen::RowVector3d::Zero();
  return distance;
}

}  // namespace

std::string_view ConstraintKindName(ConstraintKind kind) {
  switch (kind) {
    case ConstraintKind::kImage:
      return "image_px";
    case ConstraintKind::kDepth:
      return "depth_m";
    case ConstraintKind::kDeadZone:
      return "dead_zone_px";
    case ConstraintKind::kObstacle:
      return "obstacle_m";
    case ConstraintKind::kWorkspace:
      return "workspace_m";
  }
  return "unknown";
}

std::vector<ConstraintAtom> BuildConstraintAtoms(const PlanningScene& scene, const PlanConstraints& constraints) {
  std::vector<ConstraintAtom> atoms;
  for (int i = 0; i < static_cast<int>(scene.points_initial.size()); ++i)
    AddFeatureAtoms(scene, constraints, i, &atoms);
  for (int i = 0; i < static_cast<int>(constraints.obstacles.size()); ++i) {
    const Obstacle& o = constraints.obstacles[i];
    atoms.push_back({ConstraintKind::kObstacle, i, ImageSide::kLeft, o.safe_distance_m, o.safe_distance_m,
                     o.center_initial_m, 0.0});
  }
  const double workspace_reference = std::max(scene.t_initial_desired.norm(), scene.depth_scale);
  for (int i = 0; i < static_cast<int>(constraints.workspace.size()); ++i) {
    const WorkspaceHalfSpace& h = constraints.workspace[i];
    const double norm = h.normal_initial.norm();
    atoms.push_back({ConstraintKind::kWorkspace, i, ImageSide::kLeft, 0.0, workspace_reference, h.normal_initial / norm,
                     h.offset_m / norm});
  }
  return atoms;
}

std::optional<Eigen::Vector2d> CorrectedPixel(const PlanningScene& scene, int feature,
                                              const Eigen::Matrix3d& R_initial_camera,
                                              const Eigen::Vector3d& t_initial_camera, double w) {
  const Eigen::Vector3d p_camera = R_initial_camera.transpose() * (scene.points_initial[feature] - t_initial_camera);
  const std::optional<Eigen::Vector2d> pixel = scene.camera.Project(p_camera);
  if (!pixel) return std::nullopt;
  return Eigen::Vector2d(*pixel + Correction(scene, feature, w));
}

bool EvaluateAtoms(const CameraPath& path, const PlanningScene& scene, const std::vector<ConstraintAtom>& atoms,
                   double w, Eigen::VectorXd* values, Eigen::MatrixXd* jacobian) {
  const PathPoint point(path, w);
  const int n = path.FreeCoefficientCount();
  values->resize(atoms.size());
  if (jacobian) jacobian->setZero(atoms.size(), n);
  // Feature atoms come in runs per feature: compute the point, its pixel and
  // their Jacobians once per run.
  int cached_feature = -1;
  Eigen::Vector3d c;
  std::optional<FeaturePixel> pixel;
  Eigen::MatrixXd dc_dx;
  const Eigen::RowVectorXd d_norm_dx = jacobian ? point.NormSquaredGradient() : Eigen::RowVectorXd();
  const Eigen::MatrixXd dt_dx = jacobian ? point.TranslationJacobian() : Eigen::MatrixXd();
  bool projectable = true;
  for (size_t a = 0; a < atoms.size(); ++a) {
    const ConstraintAtom& atom = atoms[a];
    Eigen::RowVector3d d_value;
    if (!IsFeatureAtom(atom)) {
      (*values)(a) = TranslationAtomValue(atom, point.t(), &d_value);
      if (jacobian) jacobian->row(a) = d_value * dt_dx;
      continue;
    }
    if (atom.index != cached_feature) {
      cached_feature = atom.index;
      const Eigen::Vector3d& h = scene.points_initial[atom.index];
      c = point.ScaledPoint(h);
      pixel = PixelOf(scene, atom.index, c, w);
      if (jacobian) dc_dx = point.ScaledPointJacobian(h);
    }
    if (!pixel && atom.kind != ConstraintKind::kDepth) {
      projectable = false;
      (*values)(a) = -atom.reference;  // undefined; reported as a violation
      continue;
    }
    double d_value_d_norm = 0.0;
    const FeaturePixel none{Eigen::Vector2d::Zero(), Eigen::Matrix<double, 2, 3>::Zero()};
    (*values)(a) =
        FeatureAtomValue(atom, scene, pixel ? *pixel : none, c, point.NormSquared(), &d_value, &d_value_d_norm);
    if (jacobian) jacobian->row(a) = d_value * dc_dx + d_value_d_norm * d_norm_dx;
  }
  return projectable;
}

}  // namespace vsplan
