#include "vsplan/core/control/interaction_matrix.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "vsplan/core/base/result.h"

namespace vsplan {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// The rare path: the stacked L and its SVD pseudo-inverse.
Vector6d SolveBySvd(std::span<const Eigen::Vector2d> points, std::span<const double> depths,
                    std::span<const Eigen::Vector2d> rhs) {
  const Eigen::Index n = static_cast<Eigen::Index>(points.size());
  Eigen::Matrix<double, Eigen::Dynamic, 6> L(2 * n, 6);
  Eigen::VectorXd r(2 * n);
  for (Eigen::Index j = 0; j < n; ++j) {
    L.middleRows<2>(2 * j) = PointInteractionMatrix(points[j], depths[j]);
    r.segment<2>(2 * j) = rhs[j];
  }
  Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 6>> svd(L, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(kPseudoInverseThreshold);
  return svd.solve(r);
}

// The angular block: independent of the depth (any value gives it).
Eigen::Matrix<double, 2, 3> AngularRows(const Eigen::Vector2d& point) {
  return PointInteractionMatrix(point, 1.0).rightCols<3>();
}

}  // namespace

InteractionRows PointInteractionMatrix(const Eigen::Vector2d& virtual_point, double depth) {
  const double x = virtual_point.x();
  const double y = virtual_point.y();
  const double inverse_depth = 1.0 / depth;
  InteractionRows L;
  L << -inverse_depth, 0.0, x * inverse_depth, x * y, -(1.0 + x * x), y,  //
      0.0, -inverse_depth, y * inverse_depth, 1.0 + y * y, -x * y, -x;
  return L;
}

Vector6d SolveInteraction(std::span<const Eigen::Vector2d> virtual_points, std::span<const double> depths,
                          std::span<const Eigen::Vector2d> rhs) {
  VSPLAN_CHECK(virtual_points.size() == depths.size() && virtual_points.size() == rhs.size());
  Matrix6d normal = Matrix6d::Zero();
  Vector6d projected = Vector6d::Zero();
  for (std::size_t j = 0; j < virtual_points.size(); ++j) {
    const InteractionRows L = PointInteractionMatrix(virtual_points[j], depths[j]);
    normal.noalias() += L.transpose() * L;
    projected.noalias() += L.transpose() * rhs[j];
  }
  const Eigen::LDLT<Matrix6d> ldlt(normal);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() && ldlt.rcond() > kNormalEquationsMinRcond)
    return ldlt.solve(projected);
  return SolveBySvd(virtual_points, depths, rhs);
}

Eigen::Vector3d SolveInteractionRotation(std::span<const Eigen::Vector2d> virtual_points,
                                         std::span<const Eigen::Vector2d> rhs) {
  VSPLAN_CHECK(virtual_points.size() == rhs.size());
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d projected = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < virtual_points.size(); ++j) {
    const Eigen::Matrix<double, 2, 3> L = AngularRows(virtual_points[j]);
    normal.noalias() += L.transpose() * L;
    projected.noalias() += L.transpose() * rhs[j];
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(normal);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() && ldlt.rcond() > kNormalEquationsMinRcond)
    return ldlt.solve(projected);
  const Eigen::Index n = static_cast<Eigen::Index>(virtual_points.size());
  Eigen::Matrix<double, Eigen::Dynamic, 3> L(2 * n, 3);
  Eigen::VectorXd r(2 * n);
  for (Eigen::Index j = 0; j < n; ++j) {
    L.middleRows<2>(2 * j) = AngularRows(virtual_points[j]);
    r.segment<2>(2 * j) = rhs[j];
  }
  Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 3>> svd(L, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(kPseudoInverseThreshold);
  return svd.solve(r);
}

}  // namespace vsplan
