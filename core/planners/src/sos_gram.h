#pragma once
// Gram (SMR) matrices of univariate polynomials that are nonnegative on
// w in [0, 1], the building block of the SOS planner (sos_planner.h).
//
// The Lukács form on [0, 1] with the basis z_k = (w^i (1 - w)^(k - i))_{i=0..k}
// (a basis of the polynomials of degree <= k, like the monomials of Chesi
// 2009 (6), but as well conditioned on [0, 1] as the Bernstein basis):
//   degree d = 2k:     p = z_k^T G0 z_k + w (1 - w) z_{k-1}^T G1 z_{k-1},
//   degree d = 2k + 1: p = w z_k^T G0 z_k + (1 - w) z_k^T G1 z_k.
// By the Markov–Lukács theorem (Lukács 1918; stated in Powers & Reznick,
// "Polynomials that are positive on an interval", Trans. AMS 352 (2000)) a
// polynomial of degree <= d is >= 0 on [0, 1] if and only if it has this form
// with G0, G1 positive semidefinite (the degree-d form also covers every lower
// degree: w (1 - w) = w^2 (1 - w) + w (1 - w)^2 and w = w^2 + w (1 - w)). It
// is Chesi (34)–(36) with the multiplier w (1 - w) (or w and 1 - w) chosen so
// that the condition is exact, not only sufficient.
//
// Every term of both forms is homogeneous of degree d in (w, 1 - w): entry
// (i, j) of G0 contributes B_s = w^s (1 - w)^(d - s) with s = i + j (even d)
// or i + j + 1 (odd d), entry (i, j) of G1 contributes B_s with s = i + j + 1
// (even) or i + j (odd). So the coefficient identities are read in the
// scaled Bernstein basis p = sum_s b_s B_s, b_s = sum_{k <= s} C(d - k, s - k)
// a_k for p = sum_k a_k w^k, with no cross terms between degrees.
//
// Every pair (G0, G1) representing p is P(p) + sum_l alpha_l L_l (Chesi (7)):
//   - P(p), a particular pair linear in b (the SMR matrix of Chesi (8)):
//     b_s at the canonical place (floor(s'/2), ceil(s'/2)) of the Gram matrix
//     that holds degree s, with s' = s in G0 (even d) and s' = s - 1 in G0
//     (odd d, s >= 1), b_0 at (0, 0) of G1 (odd d);
//   - L_1 .. L_q, a basis of the pairs whose polynomial is zero (the linear
//     space of Chesi (9), of dimension (11) extended to two matrices).
//
// Thread-safety: pure functions.

#include <Eigen/Core>
#include <vector>

#include "vsplan/core/path/polynomial.h"

namespace vsplan {

// The sizes of G0 and G1 for a degree bound d: d = 2k gives k + 1 and k (no
// G1 when d = 0); d = 2k + 1 gives k + 1 and k + 1.
struct LukacsShape {
  int degree = 0;
  int size_0 = 1;
  int size_1 = 0;
  bool odd() const { return degree % 2 == 1; }
};
LukacsShape LukacsShapeOf(int degree);  // precondition (checked): degree >= 0

// The polynomial of the Lukács form above. Preconditions (checked): the
// matrices have the sizes of LukacsShapeOf(degree). Exact up to the rounding
// of the sums and products of the entries.
Polynomial LukacsPolynomial(int degree, const Eigen::MatrixXd& gram_0, const Eigen::MatrixXd& gram_1);

// The scaled Bernstein coefficients b_0 .. b_d of p (above), exact for
// integer coefficients. Precondition (checked): p.Degree() <= degree.
std::vector<double> ScaledBernsteinCoefficients(const Polynomial& p, int degree);

// One entry of G0 (gram 0) or G1 (gram 1): the value sits at (row, col) and
// (col, row); row <= col.
struct GramEntry {
  int gram = 0;
  int row = 0;
  int col = 0;
  double value = 0.0;
};

// P(p), exact zeros left out. Precondition (checked): p.Degree() <= shape.degree.
std::vector<GramEntry> ParticularGram(const LukacsShape& shape, const Polynomial& p);

// L_1 .. L_q with entries +-1 and +-1/2,
//   q = size_0 (size_0 + 1) / 2 + size_1 (size_1 + 1) / 2 - (degree + 1):
// every entry of G0 and G1 other than the canonical place of its degree s,
// minus that canonical place. Every element has a pivot entry that no other
// element touches, so they are independent, and there are as many as the
// kernel's dimension (each B_s has exactly one canonical place).
std::vector<std::vector<GramEntry>> GramNullspaceBasis(const LukacsShape& shape);

// G += scale * entries (both triangles). Preconditions (checked): the
// entries fit the matrices.
void AddGramEntries(const std::vector<GramEntry>& entries, double scale, Eigen::MatrixXd* gram_0,
                    Eigen::MatrixXd* gram_1);

}  // namespace vsplan
