#include "vsplan/core/path/camera_path.h"

#include <Eigen/Geometry>
#include <cmath>

#include "vsplan/core/base/result.h"
#include "vsplan/core/geometry/rotation.h"

namespace vsplan {

namespace {

// sum_i c_i w^i and its derivative, Horner's rule; coefficients lowest first.
template <class Vector>
Vector EvaluateVectorPolynomial(const std::vector<Vector>& coefficients, double w) {
  Vector value = Vector::Zero();
  for (auto it = coefficients.rbegin(); it != coefficients.rend(); ++it) value = value * w + *it;
  return value;
}

template <class Vector>
Vector EvaluateVectorPolynomialDerivative(const std::vector<Vector>& coefficients, double w) {
  Vector value = Vector::Zero();
  for (size_t i = coefficients.size(); i-- > 1;) value = value * w + static_cast<double>(i) * coefficients[i];
  return value;
}

// Chesi (25): coefficients 0 = start, 1..d-1 = free, d = end - start - sum(free).
template <class Vector>
std::vector<Vector> WithBoundaryConditions(const Vector& start, const Vector& end, int degree,
                                           const std::vector<Vector>& free) {
  VSPLAN_CHECK(degree >= 1);
  VSPLAN_CHECK(free.empty() || static_cast<int>(free.size()) == degree - 1);
  std::vector<Vector> coefficients(degree + 1, Vector::Zero());
  coefficients[0] = start;
  Vector top = end - start;
  for (int i = 1; i < degree; ++i) {
    if (!free.empty()) coefficients[i] = free[i - 1];
    top -= coefficients[i];
  }
  coefficients[degree] = top;
  return coefficients;
}

// E(r) of Chesi (18) for any ring with +, -, * and scalar * (double or
// Polynomial): entry (i, j) of the matrix, row-major.
template <class T>
std::array<T, 9> EulerMatrixEntries(const T& a, const T& b, const T& c, const T& d) {
  return {a * a - b * b - c * c + d * d, 2.0 * (a * b - c * d),          2.0 * (a * c + b * d),
          2.0 * (a * b + c * d),         -a * a + b * b - c * c + d * d, 2.0 * (b * c - a * d),
          2.0 * (a * c - b * d),         2.0 * (b * c + a * d),          -a * a - b * b + c * c + d * d};
}

// The k-th component of vector coefficients as a scalar polynomial.
template <class Vector>
Polynomial ComponentPolynomial(const std::vector<Vector>& coefficients, int k) {
  std::vector<double> scalars;
  for (const Vector& coefficient : coefficients) scalars.push_back(coefficient(k));
  return Polynomial(scalars);
}

}  // namespace

Eigen::Vector4d EulerParametersOf(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  Eigen::Vector4d r(q.x(), q.y(), q.z(), q.w());
  return r(3) < 0.0 ? Eigen::Vector4d(-r) : r;
}

Eigen::Matrix3d EulerMatrix(const Eigen::Vector4d& r) {
  const std::array<double, 9> entries = EulerMatrixEntries(r(0), r(1), r(2), r(3));
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(entries.data());
}

CameraPath::CameraPath(const Eigen::Matrix3d& R_initial_desired, const Eigen::Vector3d& t_initial_desired,
                       int rotation_degree, int translation_degree, const std::vector<Eigen::Vector4d>& free_rotation,
                       const std::vector<Eigen::Vector3d>& free_translation)
    : rotation_coefficients_(WithBoundaryConditions<Eigen::Vector4d>(
          Eigen::Vector4d(0.0, 0.0, 0.0, 1.0), EulerParametersOf(R_initial_desired), rotation_degree, free_rotation)),
      translation_coefficients_(WithBoundaryConditions<Eigen::Vector3d>(Eigen::Vector3d::Zero(), t_initial_desired,
                                                                        translation_degree, free_translation)) {}

CameraPath CameraPath::FromFreeCoefficients(const Eigen::Matrix3d& R_initial_desired,
                                            const Eigen::Vector3d& t_initial_desired, int rotation_degree,
                                            int translation_degree, const Eigen::VectorXd& x) {
  VSPLAN_CHECK(rotation_degree >= 1 && translation_degree >= 1);
  VSPLAN_CHECK(x.size() == FreeCoefficientCount(rotation_degree, translation_degree));
  std::vector<Eigen::Vector4d> free_rotation;
  std::vector<Eigen::Vector3d> free_translation;
  for (int i = 0; i < rotation_degree - 1; ++i) free_rotation.push_back(x.segment<4>(4 * i));
  const int offset = 4 * (rotation_degree - 1);
  for (int i = 0; i < translation_degree - 1; ++i) free_translation.push_back(x.segment<3>(offset + 3 * i));
  return CameraPath(R_initial_desired, t_initial_desired, rotation_degree, translation_degree, free_rotation,
                    free_translation);
}

Eigen::VectorXd CameraPath::FreeCoefficients() const {
  Eigen::VectorXd x(FreeCoefficientCount());
  const int sigma = rotation_degree();
  for (int i = 1; i < sigma; ++i) x.segment<4>(4 * (i - 1)) = rotation_coefficients_[i];
  for (int i = 1; i < translation_degree(); ++i)
    x.segment<3>(4 * (sigma - 1) + 3 * (i - 1)) = translation_coefficients_[i];
  return x;
}

double CameraPath::FreeCoefficientWeight(int i, int degree, double w) {
  double w_i = 1.0;
  for (int k = 0; k < i; ++k) w_i *= w;
  double w_degree = w_i;
  for (int k = i; k < degree; ++k) w_degree *= w;
  return w_i - w_degree;
}

Eigen::Vector4d CameraPath::EulerParameters(double w) const {
  return EvaluateVectorPolynomial(rotation_coefficients_, w);
}

Eigen::Vector4d CameraPath::EulerParametersDerivative(double w) const {
  return EvaluateVectorPolynomialDerivative(rotation_coefficients_, w);
}

Eigen::Matrix3d CameraPath::R_initial_camera(double w) const {
  const Eigen::Vector4d r = EulerParameters(w);
  return EulerMatrix(r) / r.squaredNorm();
}

Eigen::Vector3d CameraPath::t_initial_camera(double w) const {
  return EvaluateVectorPolynomial(translation_coefficients_, w);
}

Eigen::Vector3d CameraPath::TranslationDerivative(double w) const {
  return EvaluateVectorPolynomialDerivative(translation_coefficients_, w);
}

Eigen::Matrix3d CameraPath::RotationDerivative(double w) const {
  const Eigen::Vector4d r = EulerParameters(w);
  const Eigen::Vector4d dr = EulerParametersDerivative(w);
  // E is a quadratic form Q(r): Q(r + d) - Q(r - d) = 4 B(r, d) and
  // dQ(r(w))/dw = 2 B(r, dr/dw), so dE/dw = (E(r + dr) - E(r - dr)) / 2 exactly.
  const Eigen::Matrix3d dE = 0.5 * (EulerMatrix(r + dr) - EulerMatrix(r - dr));
  const double norm_squared = r.squaredNorm();
  return (dE * norm_squared - EulerMatrix(r) * 2.0 * r.dot(dr)) / (norm_squared * norm_squared);
}

Eigen::Vector3d CameraPath::AngularRateCamera(double w) const {
  const Eigen::Matrix3d omega_hat = R_initial_camera(w).transpose() * RotationDerivative(w);
  return Eigen::Vector3d(omega_hat(2, 1) - omega_hat(1, 2), omega_hat(0, 2) - omega_hat(2, 0),
                         omega_hat(1, 0) - omega_hat(0, 1)) /
         2.0;
}

Eigen::Vector3d CameraPath::ScaledPointInCamera(const Eigen::Vector3d& h_initial, double w) const {
  return EulerMatrix(EulerParameters(w)).transpose() * (h_initial - t_initial_camera(w));
}

std::array<Polynomial, 4> CameraPath::EulerParameterPolynomials() const {
  return {ComponentPolynomial(rotation_coefficients_, 0), ComponentPolynomial(rotation_coefficients_, 1),
          ComponentPolynomial(rotation_coefficients_, 2), ComponentPolynomial(rotation_coefficients_, 3)};
}

std::array<Polynomial, 3> CameraPath::TranslationPolynomials() const {
  return {ComponentPolynomial(translation_coefficients_, 0), ComponentPolynomial(translation_coefficients_, 1),
          ComponentPolynomial(translation_coefficients_, 2)};
}

std::array<Polynomial, 3> CameraPath::ScaledPointPolynomials(const Eigen::Vector3d& h_initial) const {
  const std::array<Polynomial, 4> r = EulerParameterPolynomials();
  const std::array<Polynomial, 9> E = EulerMatrixEntries(r[0], r[1], r[2], r[3]);
  const std::array<Polynomial, 3> t = TranslationPolynomials();
  std::array<Polynomial, 3> offset;
  for (int j = 0; j < 3; ++j) offset[j] = Polynomial({h_initial(j)}) - t[j];
  // c_i = sum_j E_ji (h_j - t_j): the transpose of E applied to h - t.
  std::array<Polynomial, 3> c;
  for (int i = 0; i < 3; ++i) c[i] = E[i] * offset[0] + E[3 + i] * offset[1] + E[6 + i] * offset[2];
  return c;
}

}  // namespace vsplan
