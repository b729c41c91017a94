#pragma once
// Polynomials with interval coefficients (interval.h), lowest degree first:
// p(w) = sum_k a_k w^k with a_k in coefficients()[k]. Every operation
// returns an enclosure: the exact result for any polynomials whose
// coefficients lie in the operands' intervals has its coefficients in the
// result's. Built from a path's double coefficients, these polynomials carry
// the rounding of every product and sum that forms them, which is what makes
// the positivity proofs of surd_positivity.h theorems about the double inputs
// (Moore, Kearfott & Cloud, "Introduction to Interval Analysis", SIAM 2009,
// ch. 5).

#include <vector>

#include "interval.h"
#include "vsplan/core/path/polynomial.h"

namespace vsplan {

class IntervalPolynomial {
 public:
  // The zero polynomial.
  IntervalPolynomial() : coefficients_{Interval(0.0)} {}
  explicit IntervalPolynomial(std::vector<Interval> coefficients);
  // The polynomial whose coefficients are exactly the doubles of p.
  static IntervalPolynomial Exact(const Polynomial& p);
  static IntervalPolynomial Constant(const Interval& value) { return IntervalPolynomial({value}); }

  int Degree() const { return static_cast<int>(coefficients_.size()) - 1; }
  const std::vector<Interval>& coefficients() const { return coefficients_; }

  friend IntervalPolynomial operator+(const IntervalPolynomial& a, const IntervalPolynomial& b);
  friend IntervalPolynomial operator-(const IntervalPolynomial& a, const IntervalPolynomial& b);
  friend IntervalPolynomial operator*(const IntervalPolynomial& a, const IntervalPolynomial& b);
  friend IntervalPolynomial operator*(const Interval& scalar, const IntervalPolynomial& p);

 private:
  std::vector<Interval> coefficients_;
};

// The Bernstein coefficients on [0, 1] (Farouki & Rajan, "Algorithms for
// polynomials in Bernstein form", CAGD 5 (1988)):
//   b_i = sum_{k <= i} [C(i, k) / C(n, k)] a_k,  n = p.Degree() <= kMaxCertifiedDegree,
// in interval arithmetic: every polynomial in the enclosure lies, on [0, 1],
// between the smallest lower and the largest upper bound of the b_i.
std::vector<Interval> BernsteinCoefficients(const IntervalPolynomial& p);

// The Bernstein coefficients on the two halves of the interval of b, by de
// Casteljau at t = 1/2 in interval arithmetic.
void SplitBernstein(const std::vector<Interval>& b, std::vector<Interval>* left, std::vector<Interval>* right);

// [min_i lo(b_i), max_i hi(b_i)]: encloses the polynomial on the interval of b.
Interval BernsteinHull(const std::vector<Interval>& b);

}  // namespace vsplan
