#include "homography.h"

#include <Eigen/Dense>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace vsplan {

namespace {

// Scale H so that its middle singular value is 1 (then H = R + t n^T / d
// exactly, Malis–Vargas §2) with the sign that maps bearings to their own rays.
Eigen::Matrix3d NormalizeHomography(const Eigen::Matrix3d& H, const std::vector<BearingPair>& pairs,
                                    const std::vector<int>& indices) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H);
  const double middle = svd.singularValues()(1);
  if (!(middle > 0.0)) return H;
  int positive = 0;
  for (int index : indices) {
    if (pairs[index].initial.dot(H * pairs[index].desired) > 0.0) ++positive;
  }
  const double sign = 2 * positive >= static_cast<int>(indices.size()) ? 1.0 : -1.0;
  return sign * H / middle;
}

}  // namespace

std::vector<Eigen::Matrix3d> DltHomography(const std::vector<BearingPair>& pairs, const std::vector<int>& indices,
                                           const Eigen::Matrix3d& conditioning_initial,
                                           const Eigen::Matrix3d& conditioning_desired) {
  const int n = static_cast<int>(indices.size());
  if (n < 4) return {};
  // a x (H' b) = 0, three rows per point (rank 2), H' row-major.
  // Accumulated as the 9x9 normal matrix (same null vector, O(n)).
  Eigen::Matrix<double, 9, 9> normal = Eigen::Matrix<double, 9, 9>::Zero();
  for (int k = 0; k < n; ++k) {
    const BearingPair& pair = pairs[indices[k]];
    const Eigen::Vector3d a = (conditioning_initial * pair.initial).normalized();
    const Eigen::RowVector3d b = (conditioning_desired * pair.desired).normalized().transpose();
    Eigen::Matrix<double, 3, 9> rows = Eigen::Matrix<double, 3, 9>::Zero();
    rows.block<1, 3>(0, 3) = -a.z() * b;
    rows.block<1, 3>(0, 6) = a.y() * b;
    rows.block<1, 3>(1, 0) = a.z() * b;
    rows.block<1, 3>(1, 6) = -a.x() * b;
    rows.block<1, 3>(2, 0) = -a.y() * b;
    rows.block<1, 3>(2, 3) = a.x() * b;
    normal.noalias() += rows.transpose() * rows;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eigen(normal);
  const Eigen::Matrix<double, 9, 1> h = eigen.eigenvectors().col(0);
  Eigen::Matrix3d H_conditioned;
  H_conditioned << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  const Eigen::Matrix3d H = conditioning_initial.inverse() * H_conditioned * conditioning_desired;
  if (!H.allFinite() || std::abs(H.determinant()) < 1e-14 * std::pow(H.norm(), 3)) return {};
  return {NormalizeHomography(H, pairs, indices)};
}

double HomographyTransferErrorPx(const Eigen::Matrix3d& H, const Eigen::Matrix3d& H_inverse, const BearingPair& pair) {
  const double error_initial = AngleBetween(pair.initial, H * pair.desired) * pair.pixels_per_radian_initial;
  const double error_desired = AngleBetween(pair.desired, H_inverse * pair.initial) * pair.pixels_per_radian_desired;
  // Each transfer error carries the noise of both views: halve the mean
  // square to express it as a distance in the joint image space (4-D), like
  // the Sampson error of the essential matrix.
  return 0.5 * std::sqrt(error_initial * error_initial + error_desired * error_desired);
}

std::vector<PlanarPose> DecomposeHomography(const Eigen::Matrix3d& H) {
  cv::Mat H_cv;
  cv::eigen2cv(H, H_cv);
  std::vector<cv::Mat> rotations, translations, normals;
  cv::decomposeHomographyMat(H_cv, cv::Mat::eye(3, 3, CV_64F), rotations, translations, normals);
  std::vector<PlanarPose> solutions;
  for (size_t k = 0; k < rotations.size(); ++k) {
    PlanarPose solution;
    Eigen::Vector3d t, n;
    cv::cv2eigen(rotations[k], solution.pose.R_initial_desired);
    cv::cv2eigen(translations[k], t);
    cv::cv2eigen(normals[k], n);
    const double t_norm = t.norm();
    solution.pose.t_initial_desired = t_norm > 1e-12 ? Eigen::Vector3d(t / t_norm) : Eigen::Vector3d::Zero();
    solution.normal_desired = n.normalized();
    solutions.push_back(solution);
  }
  return solutions;
}

}  // namespace vsplan
