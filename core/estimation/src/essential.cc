#include "essential.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace vsplan {

namespace {

Eigen::Matrix3d Reshape(const Eigen::Matrix<double, 9, 1>& e) {
  Eigen::Matrix3d m;
  m << e(0), e(1), e(2), e(3), e(4), e(5), e(6), e(7), e(8);
  return m;
}

// Real roots of c3 x^3 + c2 x^2 + c1 x + c0: the trigonometric or Cardano
// form of the depressed cubic, each root polished by Newton steps.
std::vector<double> RealRootsOfCubic(double c3, double c2, double c1, double c0) {
  const double scale = std::max({std::abs(c3), std::abs(c2), std::abs(c1), std::abs(c0)});
  if (!(scale > 0.0)) return {};
  std::vector<double> roots;
  if (std::abs(c3) < 1e-12 * scale) {
    if (std::abs(c2) < 1e-12 * scale) return std::abs(c1) > 0.0 ? std::vector<double>{-c0 / c1} : roots;
    const double discriminant = c1 * c1 - 4.0 * c2 * c0;
    if (discriminant < 0.0) return roots;
    const double root = std::sqrt(discriminant);
    return {(-c1 + root) / (2.0 * c2), (-c1 - root) / (2.0 * c2)};
  }
  const double a = c2 / c3, b = c1 / c3, c = c0 / c3;
  // x = y - a / 3: y^3 + p y + q = 0.
  const double p = b - a * a / 3.0;
  const double q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
  const double discriminant = q * q / 4.0 + p * p * p / 27.0;
  if (discriminant > 0.0) {
    const double root = std::sqrt(discriminant);
    roots.push_back(std::cbrt(-q / 2.0 + root) + std::cbrt(-q / 2.0 - root) - a / 3.0);
  } else {
    const double radius = 2.0 * std::sqrt(std::max(-p / 3.0, 0.0));
    const double cosine = radius > 0.0 ? std::clamp(3.0 * q / (p * radius), -1.0, 1.0) : 0.0;
    const double phi = std::acos(cosine) / 3.0;
    for (int k = 0; k < 3; ++k) roots.push_back(radius * std::cos(phi - 2.0 * M_PI * k / 3.0) - a / 3.0);
  }
  for (double& x : roots) {
    for (int step = 0; step < 2; ++step) {
      const double derivative = (3.0 * x + 2.0 * a) * x + b;
      if (std::abs(derivative) > 0.0) x -= (((x + a) * x + b) * x + c) / derivative;
    }
  }
  return roots;
}

// The nearest essential matrix (singular values (1, 1, 0); the scale is a gauge).
Eigen::Matrix3d ProjectToEssential(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal() * svd.matrixV().transpose();
}

}  // namespace

std::vector<Eigen::Matrix3d> EightPointEssential(const std::vector<BearingPair>& pairs, const std::vector<int>& indices,
                                                 const Eigen::Matrix3d& conditioning_initial,
                                                 const Eigen::Matrix3d& conditioning_desired) {
  const int n = static_cast<int>(indices.size());
  if (n < 8) return {};
  // Each row: a^T E' b = 0 with a = T_i f_i, b = T_d f_d, E' row-major.
  // The 9x9 normal matrix A^T A instead of the n x 9 design matrix: the same
  // null vectors, O(n) to build; Hartley's conditioning keeps it well scaled.
  Eigen::Matrix<double, 9, 9> normal = Eigen::Matrix<double, 9, 9>::Zero();
  for (int row = 0; row < n; ++row) {
    const BearingPair& pair = pairs[indices[row]];
    const Eigen::Vector3d a = (conditioning_initial * pair.initial).normalized();
    const Eigen::Vector3d b = (conditioning_desired * pair.desired).normalized();
    Eigen::Matrix<double, 9, 1> r;
    for (int j = 0; j < 3; ++j) r.segment<3>(3 * j) = a(j) * b;
    normal.selfadjointView<Eigen::Lower>().rankUpdate(r);
  }
  normal = normal.selfadjointView<Eigen::Lower>();
  // Eigenvalues ascending: column 0 is the least singular vector, column 1 the next.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eigen(normal);
  const Eigen::Matrix<double, 9, 1> least = eigen.eigenvectors().col(0);
  const Eigen::Matrix<double, 9, 1> next = eigen.eigenvectors().col(1);
  const auto decondition = [&](const Eigen::Matrix3d& E_conditioned) {
    return ProjectToEssential(conditioning_initial.transpose() * E_conditioned * conditioning_desired);
  };
  // The eight-point solution: the least singular vector.
  std::vector<Eigen::Matrix3d> candidates = {decondition(Reshape(least))};
  // Near-degenerate configurations (a narrow target, a rotation that mimics
  // the translation) leave a second small singular value: the eight-point
  // answer is then an arbitrary member of the pencil F1 + x F2 and its
  // projection onto the essential manifold is meaningless. The true E also
  // has det = 0, a cubic in x (as in the seven-point algorithm, Hartley &
  // Zisserman §11.1.2): its real roots join the candidates, and RANSAC
  // scores them all.
  const Eigen::Matrix3d F1 = Reshape(least);
  const Eigen::Matrix3d F2 = Reshape(next);
  const auto det = [&](double x) { return (F1 + x * F2).determinant(); };
  // det(F1 + x F2) = c3 x^3 + c2 x^2 + c1 x + c0, from four samples.
  const double d0 = det(0.0), d1 = det(1.0), dm = det(-1.0), d2 = det(2.0);
  const double c0 = d0;
  const double c2 = 0.5 * (d1 + dm) - d0;
  const double c3 = (d2 - 2.0 * d1 + d0 - 2.0 * c2) / 6.0;
  const double c1 = d1 - d0 - c2 - c3;
  for (double x : RealRootsOfCubic(c3, c2, c1, c0)) candidates.push_back(decondition(F1 + x * F2));
  return candidates;
}

std::vector<Eigen::Matrix3d> FivePointEssentialOpenCv(const std::vector<BearingPair>& pairs, double threshold_px,
                                                      int max_iterations) {
  constexpr double kMinZ = 1e-3;
  std::vector<cv::Point2d> initial, desired;
  double pixels_per_radian = 0.0;
  for (const BearingPair& pair : pairs) {
    if (pair.initial.z() <= kMinZ || pair.desired.z() <= kMinZ) continue;
    initial.emplace_back(pair.initial.x() / pair.initial.z(), pair.initial.y() / pair.initial.z());
    desired.emplace_back(pair.desired.x() / pair.desired.z(), pair.desired.y() / pair.desired.z());
    pixels_per_radian += 0.5 * (pair.pixels_per_radian_initial + pair.pixels_per_radian_desired);
  }
  if (initial.size() < 5) return {};
  pixels_per_radian /= static_cast<double>(initial.size());
  // OpenCV's E maps its first points to its second: p2^T E p1 = 0. With the
  // desired points first, E is ours: f_initial^T E f_desired = 0.
  const cv::Mat E = cv::findEssentialMat(desired, initial, cv::Mat::eye(3, 3, CV_64F), cv::RANSAC, 0.999,
                                         threshold_px / pixels_per_radian, max_iterations);
  std::vector<Eigen::Matrix3d> candidates;
  for (int block = 0; block + 3 <= E.rows; block += 3) {
    Eigen::Matrix3d candidate;
    cv::cv2eigen(E.rowRange(block, block + 3), candidate);
    if (candidate.allFinite()) candidates.push_back(candidate);
  }
  return candidates;
}

double EssentialSampsonErrorPx(const Eigen::Matrix3d& E, const BearingPair& pair) {
  const Eigen::Vector3d& f_i = pair.initial;
  const Eigen::Vector3d& f_d = pair.desired;
  const double residual = f_i.dot(E * f_d);
  // Gradients restricted to the tangent planes of the unit sphere, in px^-1.
  const Eigen::Vector3d E_fd = E * f_d;
  const Eigen::Vector3d Et_fi = E.transpose() * f_i;
  const Eigen::Vector3d g_i = (E_fd - f_i.dot(E_fd) * f_i) / pair.pixels_per_radian_initial;
  const Eigen::Vector3d g_d = (Et_fi - f_d.dot(Et_fi) * f_d) / pair.pixels_per_radian_desired;
  const double gradient_norm = std::sqrt(g_i.squaredNorm() + g_d.squaredNorm());
  if (!(gradient_norm > 0.0)) return residual == 0.0 ? 0.0 : HUGE_VAL;
  return std::abs(residual) / gradient_norm;
}

std::array<RelativePose, 4> DecomposeEssential(const Eigen::Matrix3d& E) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  Eigen::Matrix3d V = svd.matrixV();
  if (U.determinant() < 0.0) U = -U;
  if (V.determinant() < 0.0) V = -V;
  Eigen::Matrix3d W;
  W << 0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0;
  const Eigen::Matrix3d R_a = U * W * V.transpose();
  const Eigen::Matrix3d R_b = U * W.transpose() * V.transpose();
  const Eigen::Vector3d t = U.col(2);
  return {RelativePose{R_a, t}, RelativePose{R_a, -t}, RelativePose{R_b, t}, RelativePose{R_b, -t}};
}

}  // namespace vsplan
