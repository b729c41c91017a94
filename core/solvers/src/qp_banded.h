#pragma once
// A small convex QP solver for banded least-squares problems (internal to
// core): a primal–dual interior-point method with Mehrotra's
// predictor–corrector (Nocedal–Wright, Numerical Optimization, 2nd ed.,
// §16.6, Algorithm 14.3) on the elastic (l1 exact-penalty) form
//
//   minimize    1/2 |J x - d|^2 + penalty * sum_i weight_i e_i
//   subject to  a_i^T x - e_i <= b_i,   e_i >= 0,       i = 1..m,
//
// which is feasible for every x, so infeasibility shows as e > 0 on the rows
// that cannot hold instead of a failed solve. When the original problem
// (e = 0) is feasible and penalty * weight_i exceeds every multiplier, the
// solutions coincide (exact penalty; Nocedal–Wright Theorem 17.3). The
// objective is scaled so that the multipliers are O(1) (see the .cc), and the
// penalty is given in those units.
//
// The objective is kept as residual rows J, not as H = J^T J: the PBVS cost
// (a sum of squared third differences over Ts^3 and lower ones) has
// cond(J^T J) ~ 1e12 for N = 300, and forming H x would lose every digit of
// its smooth components. The Newton matrix H + A^T E^-1 A is factorized by a
// banded Cholesky in O(n bandwidth^2) and each solve is refined against the
// factored operator J^T J + A^T E^-1 A, whose smooth part is computed to
// ~cond(J) eps instead of cond(J)^2 eps.
//
// J must have full column rank, and every row of J and of A must have its
// nonzeros within `bandwidth` columns. Deterministic, no global state,
// reentrant.

#include <Eigen/Core>
#include <chrono>
#include <optional>
#include <string_view>
#include <vector>

namespace vsplan::internal {

// A symmetric matrix stored by its lower band: entry (i, j) with
// 0 <= i - j <= bandwidth.
class BandedSymmetricMatrix {
 public:
  BandedSymmetricMatrix(int size, int bandwidth);

  int size() const { return size_; }
  int bandwidth() const { return bandwidth_; }
  void SetZero();
  // Precondition (checked): 0 <= i - j <= bandwidth.
  double& At(int i, int j);
  double At(int i, int j) const;
  // y = M x for the full symmetric matrix.
  Eigen::VectorXd Multiply(const Eigen::VectorXd& x) const;
  // In-place Cholesky M = L L^T (L in the band); false when a pivot is not
  // positive (the matrix is not positive definite to working precision).
  bool FactorizeCholesky();
  // Solves L L^T x = rhs after FactorizeCholesky.
  void SolveInPlace(Eigen::VectorXd* rhs) const;

 private:
  int size_;
  int bandwidth_;
  std::vector<double> band_;  // band_[i * (bandwidth + 1) + (i - j)]
};

// Sparse rows in compressed form: row r has the entries
// [row_start[r], row_start[r + 1]) of columns / values, and a right-hand
// side (b_i for a constraint, d_r for a residual).
struct SparseRows {
  std::vector<int> row_start{0};
  std::vector<int> columns;
  std::vector<double> values;
  std::vector<double> rhs;
  std::vector<double> penalty_weight;  // constraints: > 0, how dear breaking the row is

  int size() const { return static_cast<int>(rhs.size()); }
  void AddEntry(int column, double value) {
    columns.push_back(column);
    values.push_back(value);
  }
  // Closes the row whose entries were added since the last call.
  void FinishRow(double row_rhs, double weight = 1.0) {
    rhs.push_back(row_rhs);
    penalty_weight.push_back(weight);
    row_start.push_back(static_cast<int>(columns.size()));
  }
  // y = R x, y += R^T z.
  void Multiply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const;
  void AddTransposeMultiply(const Eigen::VectorXd& z, Eigen::VectorXd* y) const;
};

struct BandedQp {
  int variables = 0;
  int bandwidth = 0;
  SparseRows residuals;    // the objective 1/2 |J x - d|^2
  SparseRows constraints;  // a_i^T x <= b_i
};

struct BandedQpSettings {
  int max_iterations = 80;
  // Stop when the residuals of the scaled problem (multipliers O(1),
  // unit-norm rows) and the average complementarity are below this.
  double tolerance = 1e-9;
  // Penalty of the scaled problem; raised by 100 up to max_penalty_increases
  // times while some row stays broken (its multiplier then equals the
  // penalty: either the rows cannot hold, or the penalty is below the
  // multipliers of a feasible problem, which the scaling makes O(1)-O(1e3)).
  // A raised penalty that does not converge keeps the previous answer.
  double initial_penalty = 1e3;
  int max_penalty_increases = 1;
  // Starting complementarity lambda_i w_i (scaled units).
  double initial_complementarity = 1e-1;
  std::optional<std::chrono::steady_clock::time_point> deadline;
};

enum class BandedQpStatus { kOptimal, kMaxIterations, kNumericalError, kTimeLimit };
std::string_view BandedQpStatusName(BandedQpStatus status);  // "optimal", "max_iterations", ...

struct BandedQpSolution {
  BandedQpStatus status = BandedQpStatus::kNumericalError;
  Eigen::VectorXd x;
  Eigen::VectorXd elastic;      // e_i >= 0: how far row i is broken, units of the row
  int broken_rows = 0;          // rows with e_i above the solver's tolerance (1e-8 of the unit-norm row)
  Eigen::VectorXd multipliers;  // lambda_i of a_i^T x - e_i <= b_i (units of the objective per unit of the row)
  int iterations = 0;           // interior-point iterations, over every penalty
  int solves = 0;               // penalty levels tried
};

// Solves the elastic QP from x_start. Preconditions (checked): sizes agree,
// row supports fit in the band, J has full column rank (else
// kNumericalError).
BandedQpSolution SolveBandedQp(const BandedQp& qp, const Eigen::VectorXd& x_start,
                               const BandedQpSettings& settings = {});

}  // namespace vsplan::internal
