#pragma once
// The semidefinite programs of the SOS planner (sos_planner.h), internal:
// the margin program over the decision variables, solved on an active set of
// constraints, and the certificate program of one fixed polynomial.
//
// Both are in CSDP's dual form (sos_csdp.h), min a^T y s.t. sum_i y_i A_i - C
// = Z >= 0, with Z the Gram pairs P(p) + L(alpha) of sos_gram.h (Chesi 2009
// (7)–(12)): the coefficient identities hold by construction, and CSDP only
// has to keep Z positive semidefinite.

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <vector>

#include "sos_gram.h"
#include "vsplan/core/path/polynomial.h"

namespace vsplan::sos_internal {

// p(w; move) = constant(w) + sum_j move_j gradient[j](w): a polynomial in w that
// is affine in the decision variables `move`, the free translation
// coefficients' displacement from the straight line.
struct AffinePolynomial {
  Polynomial constant;
  std::vector<Polynomial> gradient;  // empty (no dependence) or one per variable
};

AffinePolynomial operator+(const AffinePolynomial& a, const AffinePolynomial& b);
AffinePolynomial operator-(const AffinePolynomial& a, const AffinePolynomial& b);
AffinePolynomial operator*(const Polynomial& p, const AffinePolynomial& a);
AffinePolynomial operator*(double s, const AffinePolynomial& a);
inline AffinePolynomial Fixed(const Polynomial& p) { return {p, {}}; }
int DegreeOf(const AffinePolynomial& a);                                      // over the constant and every gradient
Polynomial Evaluate(const AffinePolynomial& a, const Eigen::VectorXd& move);  // p(.; move)

// One requirement h(w; move) - m n(w) >= 0 on [0, 1], with n > 0 on [0, 1].
struct SosConstraint {
  AffinePolynomial h;
  Polynomial weight;  // n
  int degree() const { return std::max(DegreeOf(h), weight.Degree()); }
};

// The margin program on the constraints `active`:
//   max m - deviation_weight sum_j |move_j|
//   s.t. h_c(.; move) - m n_c  in the Lukács cone (c in active),
//        |move_j| <= move_bound,  m <= margin_cap,
// with |move_j| as u_j >= +-move_j. It is feasible for every move (m -> -infinity,
// n_c > 0) and bounded. The small deviation term picks, among paths of
// (nearly) the same margin, the one closest to the straight line (move = 0).
struct MarginProgramBounds {
  double move_bound = 1.0;
  double margin_cap = 1.0;
  double deviation_weight = 0.0;
};
struct MarginSolution {
  int return_code = 0;  // CSDP's (sos_csdp.h)
  int iterations = 0;
  Eigen::VectorXd move;
  double margin = 0.0;
};
MarginSolution SolveMarginProgram(const std::vector<SosConstraint>& constraints, const std::vector<int>& active,
                                  int decision_count, const MarginProgramBounds& bounds,
                                  std::chrono::steady_clock::time_point deadline);

// min over w in [0, 1] of h(w; move) / n(w), exactly (MinimumOfRatio of
// interval_minimum.h: the ends and the real roots of the derivative's numerator):
// the largest m for which the constraint holds, since the Lukács form is
// exact.
double ExactMargin(const SosConstraint& constraint, const Eigen::VectorXd& move);

// The certificate program of one polynomial p of degree <= `degree`:
//   max t  s.t.  P(p) + L(alpha) - t I >= 0,  t <= t_cap,
// which returns the Gram pair G = P(p) + L(alpha) farthest inside the cone in
// that sense: t >= 0 (so G >= 0) whenever p > 0 on [0, 1].
struct GramSolution {
  int return_code = 0;
  int iterations = 0;
  Eigen::MatrixXd gram_0;
  Eigen::MatrixXd gram_1;
};
GramSolution SolveGramProgram(const Polynomial& p, int degree, double t_cap,
                              std::chrono::steady_clock::time_point deadline);

}  // namespace vsplan::sos_internal
