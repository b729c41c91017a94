#pragma once
// A smooth nonlinear program with dense derivatives, and its solution by
// Ipopt 3.11.9 (Wächter & Biegler, "On the implementation of an
// interior-point filter line-search algorithm for large-scale nonlinear
// programming", Math. Program. 106 (2006)):
//
//   min_x f(x)   s.t.   x_lower <= x <= x_upper,   g_lower <= g(x) <= g_upper.
//
// The planners describe their problem as a DenseNlp and never see Ipopt's
// types; SolveDenseNlp owns the Ipopt application, its options, and the
// process-wide lock that Ipopt needs (solver_lock.h: it is not thread-safe).
// Infinite bounds are +-1e19, Ipopt's convention.

#include <Eigen/Core>
#include <string>

namespace vsplan {

inline constexpr double kNlpInfinity = 1e19;

class DenseNlp {
 public:
  virtual ~DenseNlp() = default;

  virtual int variable_count() const = 0;
  virtual int constraint_count() const = 0;
  virtual void Bounds(Eigen::VectorXd* x_lower, Eigen::VectorXd* x_upper, Eigen::VectorXd* g_lower,
                      Eigen::VectorXd* g_upper) const = 0;
  virtual Eigen::VectorXd StartingPoint() const = 0;

  // Each returns false when it cannot evaluate at x (Ipopt then backtracks).
  virtual bool Objective(const Eigen::VectorXd& x, double* value) = 0;
  virtual bool ObjectiveGradient(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) = 0;
  virtual bool Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* values) = 0;
  // constraint_count x variable_count.
  virtual bool ConstraintJacobian(const Eigen::VectorXd& x, Eigen::MatrixXd* jacobian) = 0;
  // objective_factor * d^2 f + sum_k multipliers_k d^2 g_k, symmetric
  // (variable_count square; only its lower triangle is read).
  virtual bool LagrangianHessian(const Eigen::VectorXd& x, double objective_factor, const Eigen::VectorXd& multipliers,
                                 Eigen::MatrixXd* hessian) = 0;
};

// A primal-dual point: x, the bound multipliers and the constraint
// multipliers.
struct NlpPoint {
  Eigen::VectorXd x, z_lower, z_upper, multipliers;
};

struct NlpSolveOptions {
  double tolerance = 1e-6;
  double acceptable_tolerance = 1e-4;
  int max_iterations = 100;
  double max_cpu_seconds = 1.0;
  // Start from this point (multipliers included) instead of StartingPoint():
  // a warm start, for a problem that changed little since that point.
  const NlpPoint* warm_start = nullptr;
};

// Solver-independent outcome; Ipopt's own status word is in NlpResult::status_name.
enum class NlpStatus {
  kSolved,          // converged to the tolerance (or the acceptable one)
  kIterationLimit,  // stopped at max_iterations; the point is the last iterate
  kTimeLimit,       // stopped at max_cpu_seconds; the point is the last iterate
  kStalled,         // no further progress (tiny steps, restoration failed); the point is usable
  kFailed,          // no usable point (infeasible, diverging, invalid options or numbers)
};

struct NlpResult {
  NlpStatus status = NlpStatus::kFailed;
  std::string status_name;  // Ipopt's, in snake case (e.g. "solve_succeeded")
  int iterations = 0;
  NlpPoint final_point;  // set unless kFailed before any iterate
  bool usable() const { return status != NlpStatus::kFailed; }
};

// Solves `nlp` with Ipopt (MUMPS, adaptive barrier, exact Hessian from
// LagrangianHessian, no output, no options file). Thread-safe: holds
// IpoptMutex() for the whole solve.
NlpResult SolveDenseNlp(DenseNlp& nlp, const NlpSolveOptions& options);

}  // namespace vsplan
