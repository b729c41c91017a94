#pragma once
// Univariate polynomials with double coefficients, the building block of the
// planner's constraint polynomials and of their certification
// (interval_minimum.h).
//
// Representation: coefficients in the monomial basis, lowest degree first:
//   p(w) = coefficients[0] + coefficients[1] w + ... + coefficients[n] w^n.
//
// Rounding model. The polynomial *is* its double coefficients: operations that
// produce coefficients say whether they are exact, and the error bounds below
// use u = 2^-53 (the unit roundoff of IEEE double, round to nearest) and
// gamma_k = k u / (1 - k u) (Higham, "Accuracy and Stability of Numerical
// Algorithms", 2nd ed., §3.1). They assume no FMA contraction and no excess
// precision, which holds for this project's ISO C++20 (-std=c++20: GCC's
// -ffp-contract=off) x86-64 SSE2 builds. Underflow is not accounted for.

#include <vector>

namespace vsplan {

// A value of p with a rigorous bound on its rounding: |value - p(w)| <= error_bound.
struct PolynomialValue {
  double value = 0.0;
  double error_bound = 0.0;
};

class Polynomial {
 public:
  // The zero polynomial.
  Polynomial();
  // Exact: trailing exact zeros are trimmed, at least one coefficient is kept.
  explicit Polynomial(std::vector<double> coefficients);

  // The constant polynomial `value` (exact).
  static Polynomial Constant(double value) { return Polynomial(std::vector<double>{value}); }

  // leading * (w - roots[0]) * ... * (w - roots[m-1]), multiplied out one
  // factor at a time. Exact when every intermediate coefficient is
  // representable (e.g. small integer or dyadic roots); otherwise each factor
  // rounds every coefficient once or twice.
  static Polynomial FromRoots(const std::vector<double>& roots, double leading = 1.0);

  // The degree after trimming; 0 for constants, the zero polynomial included.
  int Degree() const { return static_cast<int>(coefficients_.size()) - 1; }
  bool IsZero() const { return coefficients_.size() == 1 && coefficients_[0] == 0.0; }
  // True when no coefficient is NaN or infinite.
  bool IsFinite() const;
  const std::vector<double>& coefficients() const { return coefficients_; }
  // The coefficient of w^k; 0 for k > Degree().
  double Coefficient(int k) const;
  // max_k |a_k|, the scale that tolerances on p are relative to.
  double MaxAbsCoefficient() const;

  // Horner's rule. |Evaluate(w) - p(w)| <= gamma_2n sum_k |a_k| |w|^k
  // (Higham §5.1), which EvaluationErrorBound(w) bounds from above.
  double Evaluate(double w) const;
  // 2 gamma_2n sum_k |a_k| |w|^k, computed by Horner on |a_k|: a rigorous
  // bound on the rounding of Evaluate(w); the factor 2 covers the rounding of
  // the bound's own evaluation (gamma_2n << 1). Zero for constants.
  double EvaluationErrorBound(double w) const;

  // Compensated Horner (Graillat, Langlois & Louvet, "Algorithms for accurate,
  // validated and fast polynomial evaluation", Japan J. Indust. Appl. Math. 26
  // (2009)): Horner's rule with the rounding of every product and sum
  // recovered exactly (std::fma, two-sum) and added back, as accurate as
  // Horner in twice the working precision:
  //   |value - p(w)| <= u |p(w)| + gamma_2n^2 sum_k |a_k| |w|^k,
  // which error_bound bounds from above (in terms of the computed value, the
  // factor 2 again covering the bound's own rounding). About 5-9 times the cost
  // of Evaluate (16 vs 3 ns at degree 4, 105 vs 15 ns at degree 24); used for
  // the values that certify a minimum and locate roots.
  PolynomialValue EvaluateAccurately(double w) const;

  // p'(w). Coefficient k a_{k+1} rounds once; exact when k a_{k+1} is
  // representable (always for k a power of two or small-integer a).
  Polynomial Derivative() const;

  // Exact.
  Polynomial operator-() const;
  // Each coefficient rounds once (exact where the sum is representable).
  Polynomial operator+(const Polynomial& other) const;
  Polynomial operator-(const Polynomial& other) const;
  // Coefficient k of p q is sum_{i+j=k} a_i b_j in increasing i; its rounding
  // is at most gamma_{m+1} sum_{i+j=k} |a_i| |b_j|, m = min(deg p, deg q)
  // (Higham §3.1). Exact for small-integer or dyadic coefficients whose
  // products and sums are representable.
  Polynomial operator*(const Polynomial& other) const;
  // Each coefficient rounds once; exact for powers of two.
  Polynomial operator*(double scalar) const;
  Polynomial& operator+=(const Polynomial& other);
  Polynomial& operator-=(const Polynomial& other);
  Polynomial& operator*=(const Polynomial& other);
  Polynomial& operator*=(double scalar);

 private:
  void Trim();
  // sum_k |a_k| |w|^k by Horner, computed: within gamma_2n of the exact sum.
  double MagnitudeSum(double w) const;

  std::vector<double> coefficients_;
};

inline Polynomial operator*(double scalar, const Polynomial& p) { return p * scalar; }

// gamma_k = k u / (1 - k u) with u = 2^-53, rounded up; requires k u < 1/2.
double RoundingGamma(int k);

}  // namespace vsplan
