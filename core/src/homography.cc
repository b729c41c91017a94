#include "vsplan/core/homography.h"

#include <cmath>

#include <Eigen/Dense>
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

std::vector<Eigen::Matrix3d> DltHomography(const std::vector<BearingPair>& pairs,
                                           const std::vector<int>& indices,
                                           const Eigen::Matrix3d& conditioning_initial,
                                           const Eigen::Matrix3d& conditioning_desired) {
  const int n = static_cast<int>(indices.size());
  if (n < 4) return {};
  // a x (H' b) = 0, three rows per point (rank 2), H' row-major.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(std::max(3 * n, 9), 9);
  for (int k = 0; k < n; ++k) {
    const BearingPair& pair = pairs[indices[k]];
    const Eigen::Vector3d a = (conditioning_initial * pair.initial).normalized();
    const Eigen::RowVector3d b = (conditioning_desired * pair.desired).normalized().transpose();
    A.block<1, 3>(3 * k, 3) = -a.z() * b;
    A.block<1, 3>(3 * k, 6) = a.y() * b;
    A.block<1, 3>(3 * k + 1, 0) = a.z() * b;
    A.block<1, 3>(3 * k + 1, 6) = -a.x() * b;
    A.block<1, 3>(3 * k + 2, 0) = -a.y() * b;
    A.block<1, 3>(3 * k + 2, 3) = a.x() * b;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd h = svd.matrixV().col(8);
  Eigen::Matrix3d H_conditioned;
  H_conditioned << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  const Eigen::Matrix3d H = conditioning_initial.inverse() * H_conditioned * conditioning_desired;
  if (!H.allFinite() || std::abs(H.determinant()) < 1e-14 * std::pow(H.norm(), 3)) return {};
  return {NormalizeHomography(H, pairs, indices)};
}

double HomographyTransferErrorPx(const Eigen::Matrix3d& H, const Eigen::Matrix3d& H_inverse,
                                 const BearingPair& pair) {
  const double error_initial = AngleBetween(pair.initial, H * pair.desired) * pair.pixels_per_radian_initial;
  const double error_desired =
      AngleBetween(pair.desired, H_inverse * pair.initial) * pair.pixels_per_radian_desired;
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
