#include "pose_uncertainty.h"

#include <Eigen/Dense>
#include <cmath>

#include "vsplan/core/geometry/rotation.h"

namespace vsplan {

namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;

double RmsAngleDeg(const Eigen::MatrixXd& covariance_rad2) {
  return std::sqrt(std::max(covariance_rad2.trace(), 0.0)) * kDegreesPerRadian;
}

// The inverse of a symmetric positive definite matrix, or nullopt.
std::optional<Eigen::MatrixXd> InverseOf(const Eigen::MatrixXd& information) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(information);
  const Eigen::VectorXd spectrum = eigen.eigenvalues();
  if (!(spectrum.minCoeff() > 1e-12 * std::max(spectrum.maxCoeff(), 1e-300))) return std::nullopt;
  return eigen.eigenvectors() * spectrum.cwiseInverse().asDiagonal() * eigen.eigenvectors().transpose();
}

}  // namespace

std::optional<PoseUncertainty> TwoViewUncertainty(const TwoViewLocalAnalysis& analysis, TranslationModel model,
                                                  const NoiseModel& noise, const Eigen::MatrixXd* prior_information) {
  if (!analysis.valid) return std::nullopt;
  Eigen::MatrixXd information = analysis.pose_information / (noise.pixel_sigma_px * noise.pixel_sigma_px);
  if (prior_information != nullptr) information += *prior_information;
  const std::optional<Eigen::MatrixXd> covariance_or = InverseOf(information);
  if (!covariance_or) return std::nullopt;
  const Eigen::MatrixXd& covariance = *covariance_or;
  const Eigen::MatrixXd scaled = analysis.pose_sensitivity * noise.intrinsics_sigma.asDiagonal();
  const Eigen::MatrixXd with_calibration = covariance + scaled * scaled.transpose();
  PoseUncertainty uncertainty;
  uncertainty.pixel_sigma_px = noise.pixel_sigma_px;
  uncertainty.intrinsics_relative_sigma = noise.intrinsics_relative_sigma;
  uncertainty.rotation_deg = RmsAngleDeg(covariance.topLeftCorner(3, 3));
  uncertainty.rotation_with_calibration_deg = RmsAngleDeg(with_calibration.topLeftCorner(3, 3));
  if (model != TranslationModel::kZero) {
    uncertainty.translation_direction_deg = RmsAngleDeg(covariance.block(3, 3, 2, 2));
    uncertainty.translation_direction_with_calibration_deg = RmsAngleDeg(with_calibration.block(3, 3, 2, 2));
  }
  return uncertainty;
}

std::optional<PoseUncertainty> PoseToModelUncertainty(const Eigen::Matrix<double, 6, 6>& information,
                                                      const Eigen::Vector3d& t_initial_desired_m,
                                                      const NoiseModel& noise) {
  const std::optional<Eigen::MatrixXd> inverse = InverseOf(information);
  if (!inverse) return std::nullopt;
  const Eigen::MatrixXd covariance = noise.pixel_sigma_px * noise.pixel_sigma_px * *inverse;
  PoseUncertainty uncertainty;
  uncertainty.pixel_sigma_px = noise.pixel_sigma_px;
  uncertainty.intrinsics_relative_sigma = noise.intrinsics_relative_sigma;
  uncertainty.rotation_deg = RmsAngleDeg(covariance.topLeftCorner(3, 3));
  const double distance = t_initial_desired_m.norm();
  if (distance > 0.0) {
    const Eigen::Matrix<double, 2, 3> J = TangentBasis(t_initial_desired_m / distance).transpose() / distance;
    uncertainty.translation_direction_deg = RmsAngleDeg(J * covariance.bottomRightCorner(3, 3) * J.transpose());
  }
  return uncertainty;
}

}  // namespace vsplan
