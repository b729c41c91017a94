#include "sos_gram.h"

#include <algorithm>

#include "vsplan/core/base/result.h"

namespace vsplan {

namespace {

// The symmetric unit at (row, col) of Gram `gram` that contributes exactly
// B_s to the form (1 on the diagonal, 1/2 at both off-diagonal places),
// times `sign`.
GramEntry Unit(int gram, int row, int col, double sign = 1.0) {
  return {gram, row, col, row == col ? sign : 0.5 * sign};
}

// The degree s of B_s that entry (row, col) of Gram `gram` contributes to.
int DegreeOfEntry(const LukacsShape& shape, int gram, int row, int col) {
  const bool shifted = shape.odd() ? gram == 0 : gram == 1;  // w z^T G z (odd G0) or w (1 - w) z^T G z (even G1)
  return row + col + (shifted ? 1 : 0);
}

// The one place that holds B_s in P(p).
GramEntry CanonicalUnit(const LukacsShape& shape, int s, double sign = 1.0) {
  if (shape.odd() && s == 0) return Unit(1, 0, 0, sign);
  const int t = shape.odd() ? s - 1 : s;
  return Unit(0, t / 2, t - t / 2, sign);
}

bool IsCanonical(const LukacsShape& shape, int gram, int row, int col) {
  const GramEntry canonical = CanonicalUnit(shape, DegreeOfEntry(shape, gram, row, col));
  return canonical.gram == gram && canonical.row == row && canonical.col == col;
}

// B_s = w^s (1 - w)^(d - s) in the monomial basis.
Polynomial ScaledBernsteinBasis(int s, int degree) {
  Polynomial b({1.0});
  for (int i = 0; i < s; ++i) b *= Polynomial({0.0, 1.0});
  for (int i = s; i < degree; ++i) b *= Polynomial({1.0, -1.0});
  return b;
}

// sum over the entries of G of the coefficient each adds to B_s (s by entry).
void AccumulateDegrees(const LukacsShape& shape, int gram, const Eigen::MatrixXd& G, std::vector<double>* b) {
  for (int i = 0; i < G.rows(); ++i)
    for (int j = 0; j < G.cols(); ++j) (*b)[DegreeOfEntry(shape, gram, std::min(i, j), std::max(i, j))] += G(i, j);
}

double Binomial(int n, int k) {
  double value = 1.0;
  for (int i = 1; i <= k; ++i) value = value * (n - k + i) / i;  // exact for the small n here
  return value;
}

}  // namespace

LukacsShape LukacsShapeOf(int degree) {
  VSPLAN_CHECK(degree >= 0);
  const int k = degree / 2;
  return {degree, k + 1, degree % 2 == 1 ? k + 1 : k};
}

std::vector<double> ScaledBernsteinCoefficients(const Polynomial& p, int degree) {
  VSPLAN_CHECK(p.Degree() <= degree);
  // w^k = w^k (w + (1 - w))^(d - k) = sum_j C(d - k, j) B_{k + j}.
  std::vector<double> b(degree + 1, 0.0);
  for (int k = 0; k <= p.Degree(); ++k)
    for (int s = k; s <= degree; ++s) b[s] += Binomial(degree - k, s - k) * p.Coefficient(k);
  return b;
}

std::vector<GramEntry> ParticularGram(const LukacsShape& shape, const Polynomial& p) {
  const std::vector<double> b = ScaledBernsteinCoefficients(p, shape.degree);
  std::vector<GramEntry> entries;
  for (int s = 0; s <= shape.degree; ++s) {
    if (b[s] != 0.0) entries.push_back(CanonicalUnit(shape, s, b[s]));
  }
  return entries;
}

std::vector<std::vector<GramEntry>> GramNullspaceBasis(const LukacsShape& shape) {
  std::vector<std::vector<GramEntry>> basis;
  for (int gram = 0; gram < 2; ++gram) {
    const int size = gram == 0 ? shape.size_0 : shape.size_1;
    for (int row = 0; row < size; ++row) {
      for (int col = row; col < size; ++col) {
        if (IsCanonical(shape, gram, row, col)) continue;
        basis.push_back({Unit(gram, row, col), CanonicalUnit(shape, DegreeOfEntry(shape, gram, row, col), -1.0)});
      }
    }
  }
  return basis;
}

void AddGramEntries(const std::vector<GramEntry>& entries, double scale, Eigen::MatrixXd* gram_0,
                    Eigen::MatrixXd* gram_1) {
  for (const GramEntry& e : entries) {
    Eigen::MatrixXd& G = e.gram == 0 ? *gram_0 : *gram_1;
    VSPLAN_CHECK(0 <= e.row && e.row <= e.col && e.col < G.rows());
    G(e.row, e.col) += scale * e.value;
    if (e.row != e.col) G(e.col, e.row) += scale * e.value;
  }
}

Polynomial LukacsPolynomial(int degree, const Eigen::MatrixXd& gram_0, const Eigen::MatrixXd& gram_1) {
  const LukacsShape shape = LukacsShapeOf(degree);
  VSPLAN_CHECK(gram_0.rows() == shape.size_0 && gram_0.cols() == shape.size_0);
  VSPLAN_CHECK(gram_1.rows() == shape.size_1 && gram_1.cols() == shape.size_1);
  std::vector<double> b(degree + 1, 0.0);
  AccumulateDegrees(shape, 0, gram_0, &b);
  AccumulateDegrees(shape, 1, gram_1, &b);
  Polynomial p;
  for (int s = 0; s <= degree; ++s) p += b[s] * ScaledBernsteinBasis(s, degree);
  return p;
}

}  // namespace vsplan
