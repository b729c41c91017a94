#include "interval_polynomial.h"

#include <algorithm>
#include <utility>

#include "interval_minimum.h"
#include "vsplan/core/base/result.h"

namespace vsplan {

IntervalPolynomial::IntervalPolynomial(std::vector<Interval> coefficients) : coefficients_(std::move(coefficients)) {
  if (coefficients_.empty()) coefficients_.push_back(Interval(0.0));
}

IntervalPolynomial IntervalPolynomial::Exact(const Polynomial& p) {
  return IntervalPolynomial(std::vector<Interval>(p.coefficients().begin(), p.coefficients().end()));
}

IntervalPolynomial operator+(const IntervalPolynomial& a, const IntervalPolynomial& b) {
  std::vector<Interval> sum(std::max(a.coefficients_.size(), b.coefficients_.size()), Interval(0.0));
  for (size_t k = 0; k < a.coefficients_.size(); ++k) sum[k] = a.coefficients_[k];
  for (size_t k = 0; k < b.coefficients_.size(); ++k) sum[k] = sum[k] + b.coefficients_[k];
  return IntervalPolynomial(std::move(sum));
}

IntervalPolynomial operator-(const IntervalPolynomial& a, const IntervalPolynomial& b) {
  return a + Interval(-1.0) * b;
}

IntervalPolynomial operator*(const IntervalPolynomial& a, const IntervalPolynomial& b) {
  std::vector<Interval> product(a.coefficients_.size() + b.coefficients_.size() - 1, Interval(0.0));
  for (size_t i = 0; i < a.coefficients_.size(); ++i) {
    for (size_t j = 0; j < b.coefficients_.size(); ++j)
      product[i + j] = product[i + j] + a.coefficients_[i] * b.coefficients_[j];
  }
  return IntervalPolynomial(std::move(product));
}

IntervalPolynomial operator*(const Interval& scalar, const IntervalPolynomial& p) {
  std::vector<Interval> scaled = p.coefficients_;
  for (Interval& a : scaled) a = scalar * a;
  return IntervalPolynomial(std::move(scaled));
}

std::vector<Interval> BernsteinCoefficients(const IntervalPolynomial& p) {
  const int n = p.Degree();
  VSPLAN_CHECK(n <= kMaxCertifiedDegree);
  std::vector<Interval> b(n + 1);
  for (int i = 0; i <= n; ++i) {
    Interval sum = p.coefficients()[0];
    for (int k = 1; k <= i; ++k)
      sum = sum + (Interval(Binomial(i, k)) / Interval(Binomial(n, k))) * p.coefficients()[k];
    b[i] = sum;
  }
  return b;
}

void SplitBernstein(const std::vector<Interval>& b, std::vector<Interval>* left, std::vector<Interval>* right) {
  const size_t n = b.size() - 1;
  std::vector<Interval> work = b;
  left->resize(n + 1);
  right->resize(n + 1);
  (*left)[0] = work[0];
  (*right)[n] = work[n];
  for (size_t level = 1; level <= n; ++level) {
    for (size_t i = 0; i + level <= n; ++i) work[i] = Interval(0.5) * (work[i] + work[i + 1]);
    (*left)[level] = work[0];
    (*right)[n - level] = work[n - level];
  }
}

Interval BernsteinHull(const std::vector<Interval>& b) {
  double lo = b[0].lo(), hi = b[0].hi();
  for (const Interval& x : b) {
    lo = std::min(lo, x.lo());
    hi = std::max(hi, x.hi());
  }
  return Interval(lo, hi);
}

}  // namespace vsplan
