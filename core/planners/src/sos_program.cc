#include "sos_program.h"

#include <algorithm>

#include "interval_minimum.h"
#include "sos_csdp.h"
#include "vsplan/core/base/result.h"

namespace vsplan::sos_internal {

AffinePolynomial operator+(const AffinePolynomial& a, const AffinePolynomial& b) {
  AffinePolynomial sum{a.constant + b.constant, a.gradient};
  sum.gradient.resize(std::max(a.gradient.size(), b.gradient.size()));
  for (size_t j = 0; j < b.gradient.size(); ++j) sum.gradient[j] += b.gradient[j];
  return sum;
}

AffinePolynomial operator*(const Polynomial& p, const AffinePolynomial& a) {
  AffinePolynomial product{p * a.constant, {}};
  for (const Polynomial& g : a.gradient) product.gradient.push_back(p * g);
  return product;
}

AffinePolynomial operator*(double s, const AffinePolynomial& a) { return Polynomial({s}) * a; }

AffinePolynomial operator-(const AffinePolynomial& a, const AffinePolynomial& b) { return a + (-1.0) * b; }

int DegreeOf(const AffinePolynomial& a) {
  int degree = a.constant.Degree();
  for (const Polynomial& g : a.gradient) degree = std::max(degree, g.Degree());
  return degree;
}

Polynomial Evaluate(const AffinePolynomial& a, const Eigen::VectorXd& move) {
  Polynomial value = a.constant;
  for (size_t j = 0; j < a.gradient.size(); ++j) value += move(j) * a.gradient[j];
  return value;
}

double ExactMargin(const SosConstraint& constraint, const Eigen::VectorXd& move) {
  return MinimumOfRatio(Evaluate(constraint.h, move), constraint.weight).value;
}

namespace {

void AddGram(const std::vector<GramEntry>& entries, int block, double scale, std::vector<SdpEntry>* out) {
  for (const GramEntry& e : entries) out->push_back({block + e.gram, e.row, e.col, scale * e.value});
}

int AddVariable(SdpProblem* sdp, double objective) {
  sdp->objective.push_back(objective);
  sdp->variable_matrices.emplace_back();
  return static_cast<int>(sdp->objective.size()) - 1;
}

// The Gram blocks of one identity: G0 (and G1) appended to the block list.
int AddGramBlocks(const LukacsShape& shape, SdpProblem* sdp) {
  const int block = static_cast<int>(sdp->blocks.size());
  sdp->blocks.push_back({shape.size_0, false});
  if (shape.size_1 > 0) sdp->blocks.push_back({shape.size_1, false});
  return block;
}

// One SMR parameter alpha_l per kernel element L_l, Chesi (7).
void AddKernelVariables(const LukacsShape& shape, int block, SdpProblem* sdp) {
  for (const std::vector<GramEntry>& element : GramNullspaceBasis(shape))
    AddGram(element, block, 1.0, &sdp->variable_matrices[AddVariable(sdp, 0.0)]);
}

// Z = P(h(move) - m n) + L(alpha): C = -P(h constant), A_move_j = P(h gradient
// j), A_m = -P(n), A_alpha_l = L_l.
void AddMarginIdentity(const SosConstraint& constraint, int margin_variable, SdpProblem* sdp) {
  const LukacsShape shape = LukacsShapeOf(constraint.degree());
  const int block = AddGramBlocks(shape, sdp);
  AddGram(ParticularGram(shape, constraint.h.constant), block, -1.0, &sdp->constant);
  for (size_t j = 0; j < constraint.h.gradient.size(); ++j)
    AddGram(ParticularGram(shape, constraint.h.gradient[j]), block, 1.0, &sdp->variable_matrices[j]);
  AddGram(ParticularGram(shape, constraint.weight), block, -1.0, &sdp->variable_matrices[margin_variable]);
  AddKernelVariables(shape, block, sdp);
}

// The diagonal block of the bounds: bound -+ move_j >= 0, u_j -+ move_j >= 0,
// cap - m >= 0. move_j is variable j, u_j variable first_deviation + j.
void AddBoundBlock(int decision_count, int margin_variable, int first_deviation, const MarginProgramBounds& bounds,
                   SdpProblem* sdp) {
  const int block = static_cast<int>(sdp->blocks.size());
  sdp->blocks.push_back({4 * decision_count + 1, true});
  for (int j = 0; j < decision_count; ++j) {
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? -1.0 : 1.0;
      const int row = 4 * j + 2 * side;
      sdp->constant.push_back({block, row, row, -bounds.move_bound});
      sdp->variable_matrices[j].push_back({block, row, row, sign});
      sdp->variable_matrices[j].push_back({block, row + 1, row + 1, sign});
      sdp->variable_matrices[first_deviation + j].push_back({block, row + 1, row + 1, 1.0});
    }
  }
  const int row = 4 * decision_count;
  sdp->constant.push_back({block, row, row, -bounds.margin_cap});
  sdp->variable_matrices[margin_variable].push_back({block, row, row, -1.0});
}

}  // namespace

MarginSolution SolveMarginProgram(const std::vector<SosConstraint>& constraints, const std::vector<int>& active,
                                  int decision_count, const MarginProgramBounds& bounds,
                                  std::chrono::steady_clock::time_point deadline) {
  // y = (xi_0 .. xi_{n-1}, m, u_0 .. u_{n-1}, alpha ...); objective
  // min -m + deviation_weight sum_j u_j.
  SdpProblem sdp;
  for (int j = 0; j < decision_count; ++j) AddVariable(&sdp, 0.0);
  const int margin_variable = AddVariable(&sdp, -1.0);
  const int first_deviation = static_cast<int>(sdp.objective.size());
  for (int j = 0; j < decision_count; ++j) AddVariable(&sdp, bounds.deviation_weight);
  for (int c : active) AddMarginIdentity(constraints[c], margin_variable, &sdp);
  AddBoundBlock(decision_count, margin_variable, first_deviation, bounds, &sdp);
  const SdpSolution solution = SolveWithCsdp(sdp, deadline);
  MarginSolution result{solution.return_code, solution.iterations, Eigen::VectorXd::Zero(decision_count), 0.0};
  if (solution.y.size() == 0) return result;
  result.move = solution.y.head(decision_count);
  result.margin = solution.y(margin_variable);
  return result;
}

GramSolution SolveGramProgram(const Polynomial& p, int degree, double t_cap,
                              std::chrono::steady_clock::time_point deadline) {
  // y = (t, alpha ...), Z = P(p) + L(alpha) - t I, plus t_cap - t >= 0;
  // objective min -t.
  const LukacsShape shape = LukacsShapeOf(degree);
  SdpProblem sdp;
  const int t = AddVariable(&sdp, -1.0);
  const int block = AddGramBlocks(shape, &sdp);
  AddGram(ParticularGram(shape, p), block, -1.0, &sdp.constant);
  for (int i = 0; i < shape.size_0; ++i) sdp.variable_matrices[t].push_back({block, i, i, -1.0});
  for (int i = 0; i < shape.size_1; ++i) sdp.variable_matrices[t].push_back({block + 1, i, i, -1.0});
  AddKernelVariables(shape, block, &sdp);
  const int cap_block = static_cast<int>(sdp.blocks.size());
  sdp.blocks.push_back({1, true});
  sdp.constant.push_back({cap_block, 0, 0, -t_cap});
  sdp.variable_matrices[t].push_back({cap_block, 0, 0, -1.0});
  const SdpSolution solution = SolveWithCsdp(sdp, deadline);
  GramSolution result{solution.return_code, solution.iterations, Eigen::MatrixXd::Zero(shape.size_0, shape.size_0),
                      Eigen::MatrixXd::Zero(shape.size_1, shape.size_1)};
  if (solution.y.size() == 0) return result;
  AddGramEntries(ParticularGram(shape, p), 1.0, &result.gram_0, &result.gram_1);
  const std::vector<std::vector<GramEntry>> kernel = GramNullspaceBasis(shape);
  for (size_t l = 0; l < kernel.size(); ++l)
    AddGramEntries(kernel[l], solution.y(t + 1 + static_cast<int>(l)), &result.gram_0, &result.gram_1);
  return result;
}

}  // namespace vsplan::sos_internal
