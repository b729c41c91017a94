#include "vsplan/core/path/polynomial.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "vsplan/core/base/result.h"

namespace vsplan {

Polynomial::Polynomial() : coefficients_{0.0} {}

Polynomial::Polynomial(std::vector<double> coefficients) : coefficients_(std::move(coefficients)) { Trim(); }

void Polynomial::Trim() {
  while (coefficients_.size() > 1 && coefficients_.back() == 0.0) coefficients_.pop_back();
  if (coefficients_.empty()) coefficients_.push_back(0.0);
}

Polynomial Polynomial::FromRoots(const std::vector<double>& roots, double leading) {
  Polynomial p({leading});
  for (const double root : roots) p *= Polynomial({-root, 1.0});
  return p;
}

bool Polynomial::IsFinite() const {
  return std::all_of(coefficients_.begin(), coefficients_.end(), [](double a) { return std::isfinite(a); });
}

double Polynomial::Coefficient(int k) const {
  return k >= 0 && k <= Degree() ? coefficients_[static_cast<size_t>(k)] : 0.0;
}

double Polynomial::MaxAbsCoefficient() const {
  double max_abs = 0.0;
  for (const double a : coefficients_) max_abs = std::max(max_abs, std::abs(a));
  return max_abs;
}

double Polynomial::Evaluate(double w) const {
  double y = coefficients_.back();
  for (int k = Degree() - 1; k >= 0; --k) y = y * w + coefficients_[static_cast<size_t>(k)];
  return y;
}

double Polynomial::MagnitudeSum(double w) const {
  const double abs_w = std::abs(w);
  double y = std::abs(coefficients_.back());
  for (int k = Degree() - 1; k >= 0; --k) y = y * abs_w + std::abs(coefficients_[static_cast<size_t>(k)]);
  return y;
}

double Polynomial::EvaluationErrorBound(double w) const {
  const int n = Degree();
  return n == 0 ? 0.0 : 2.0 * RoundingGamma(2 * n) * MagnitudeSum(w);
}

PolynomialValue Polynomial::EvaluateAccurately(double w) const {
  const int n = Degree();
  double s = coefficients_.back();
  double correction = 0.0;
  for (int k = n - 1; k >= 0; --k) {
    const double product = s * w;
    const double product_error = std::fma(s, w, -product);  // exact
    const double a = coefficients_[static_cast<size_t>(k)];
    s = product + a;
    const double z = s - product;
    const double sum_error = (product - (s - z)) + (a - z);  // Knuth's two-sum: exact
    correction = correction * w + (product_error + sum_error);
  }
  const double value = s + correction;
  if (n == 0) return PolynomialValue{value, 0.0};
  constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2.0;
  const double gamma = RoundingGamma(2 * n);
  // |p(w)| <= |value| + bound, so bound = (u |value| + G) / (1 - u); the
  // factor 1 + 8u covers 1 / (1 - u) and the roundings of this line.
  const double bound =
      (kUnitRoundoff * std::abs(value) + 2.0 * gamma * gamma * MagnitudeSum(w)) * (1.0 + 8.0 * kUnitRoundoff);
  return PolynomialValue{value, bound};
}

Polynomial Polynomial::Derivative() const {
  const int n = Degree();
  if (n == 0) return Polynomial();
  std::vector<double> d(static_cast<size_t>(n));
  for (int k = 1; k <= n; ++k) d[static_cast<size_t>(k - 1)] = k * coefficients_[static_cast<size_t>(k)];
  return Polynomial(std::move(d));
}

Polynomial Polynomial::operator-() const { return *this * -1.0; }

Polynomial Polynomial::operator+(const Polynomial& other) const {
  Polynomial sum = *this;
  sum += other;
  return sum;
}

Polynomial Polynomial::operator-(const Polynomial& other) const {
  Polynomial difference = *this;
  difference -= other;
  return difference;
}

Polynomial Polynomial::operator*(const Polynomial& other) const {
  std::vector<double> product(coefficients_.size() + other.coefficients_.size() - 1, 0.0);
  for (size_t i = 0; i < coefficients_.size(); ++i) {
    for (size_t j = 0; j < other.coefficients_.size(); ++j) product[i + j] += coefficients_[i] * other.coefficients_[j];
  }
  return Polynomial(std::move(product));
}

Polynomial Polynomial::operator*(double scalar) const {
  Polynomial scaled = *this;
  scaled *= scalar;
  return scaled;
}

Polynomial& Polynomial::operator+=(const Polynomial& other) {
  if (other.coefficients_.size() > coefficients_.size()) coefficients_.resize(other.coefficients_.size(), 0.0);
  for (size_t k = 0; k < other.coefficients_.size(); ++k) coefficients_[k] += other.coefficients_[k];
  Trim();
  return *this;
}

Polynomial& Polynomial::operator-=(const Polynomial& other) {
  if (other.coefficients_.size() > coefficients_.size()) coefficients_.resize(other.coefficients_.size(), 0.0);
  for (size_t k = 0; k < other.coefficients_.size(); ++k) coefficients_[k] -= other.coefficients_[k];
  Trim();
  return *this;
}

Polynomial& Polynomial::operator*=(const Polynomial& other) { return *this = *this * other; }

Polynomial& Polynomial::operator*=(double scalar) {
  for (double& a : coefficients_) a *= scalar;
  Trim();
  return *this;
}

double RoundingGamma(int k) {
  constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2.0;
  const double k_u = k * kUnitRoundoff;  // exact: k < 2^53
  VSPLAN_CHECK(k >= 0 && k_u < 0.5);
  return std::nextafter(k_u / (1.0 - k_u), std::numeric_limits<double>::infinity());
}

}  // namespace vsplan
