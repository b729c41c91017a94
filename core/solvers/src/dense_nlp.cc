#include "dense_nlp.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <mutex>
#include <string>

#include "solver_lock.h"

namespace vsplan {

namespace {

// Ipopt's TNLP interface over a DenseNlp: dense Jacobian and the lower
// triangle of the Hessian, C-style indices.
class DenseTnlp : public Ipopt::TNLP {
 public:
  DenseTnlp(DenseNlp& nlp, const NlpPoint* warm_start) : nlp_(nlp), warm_start_(warm_start) {}

  const NlpPoint& final_point() const { return final_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = nlp_.variable_count();
    m = nlp_.constraint_count();
    nnz_jac_g = n * m;
    nnz_h_lag = n * (n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    Eigen::VectorXd x_lower, x_upper, g_lower, g_upper;
    nlp_.Bounds(&x_lower, &x_upper, &g_lower, &g_upper);
    Eigen::Map<Eigen::VectorXd>(x_l, n) = x_lower;
    Eigen::Map<Eigen::VectorXd>(x_u, n) = x_upper;
    Eigen::Map<Eigen::VectorXd>(g_l, m) = g_lower;
    Eigen::Map<Eigen::VectorXd>(g_u, m) = g_upper;
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool init_z, Ipopt::Number* z_lower,
                          Ipopt::Number* z_upper, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override {
    if (warm_start_ == nullptr) {
      Eigen::Map<Eigen::VectorXd>(x, n) = nlp_.StartingPoint();
      return true;
    }
    Eigen::Map<Eigen::VectorXd>(x, n) = warm_start_->x;
    if (init_z) {
      Eigen::Map<Eigen::VectorXd>(z_lower, n) = warm_start_->z_lower;
      Eigen::Map<Eigen::VectorXd>(z_upper, n) = warm_start_->z_upper;
    }
    if (init_lambda) {
      // Constraints added since the warm point start with zero multipliers.
      for (Ipopt::Index k = 0; k < m; ++k)
        lambda[k] = k < warm_start_->multipliers.size() ? warm_start_->multipliers(k) : 0.0;
    }
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& value) override {
    return nlp_.Objective(Point(n, x), &value);
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* gradient) override {
    Eigen::VectorXd g;
    if (!nlp_.ObjectiveGradient(Point(n, x), &g)) return false;
    Eigen::Map<Eigen::VectorXd>(gradient, n) = g;
    return true;
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    Eigen::VectorXd values;
    if (!nlp_.Constraints(Point(n, x), &values)) return false;
    Eigen::Map<Eigen::VectorXd>(g, m) = values;
    return true;
  }

  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index, Ipopt::Index* rows,
                  Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      for (Ipopt::Index k = 0, e = 0; k < m; ++k) {
        for (Ipopt::Index j = 0; j < n; ++j, ++e) rows[e] = k, cols[e] = j;
      }
      return true;
    }
    Eigen::MatrixXd jacobian;
    if (!nlp_.ConstraintJacobian(Point(n, x), &jacobian)) return false;
    for (Ipopt::Index k = 0, e = 0; k < m; ++k) {
      for (Ipopt::Index j = 0; j < n; ++j, ++e) values[e] = jacobian(k, j);
    }
    return true;
  }

  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number objective_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols,
              Ipopt::Number* values) override {
    if (values == nullptr) {
      for (Ipopt::Index i = 0, e = 0; i < n; ++i) {
        for (Ipopt::Index j = 0; j <= i; ++j, ++e) rows[e] = i, cols[e] = j;
      }
      return true;
    }
    Eigen::MatrixXd hessian;
    if (!nlp_.LagrangianHessian(Point(n, x), objective_factor, Eigen::Map<const Eigen::VectorXd>(lambda, m), &hessian))
      return false;
    for (Ipopt::Index i = 0, e = 0; i < n; ++i) {
      for (Ipopt::Index j = 0; j <= i; ++j, ++e) values[e] = hessian(i, j);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number* z_lower,
                         const Ipopt::Number* z_upper, Ipopt::Index m, const Ipopt::Number*,
                         const Ipopt::Number* lambda, Ipopt::Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    final_.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    final_.z_lower = Eigen::Map<const Eigen::VectorXd>(z_lower, n);
    final_.z_upper = Eigen::Map<const Eigen::VectorXd>(z_upper, n);
    final_.multipliers = Eigen::Map<const Eigen::VectorXd>(lambda, m);
  }

 private:
  static Eigen::VectorXd Point(Ipopt::Index n, const Ipopt::Number* x) {
    return Eigen::Map<const Eigen::VectorXd>(x, n);
  }

  DenseNlp& nlp_;
  const NlpPoint* warm_start_;
  NlpPoint final_;
};

std::string IpoptStatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "solve_succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "solved_to_acceptable_level";
    case Ipopt::Infeasible_Problem_Detected:
      return "infeasible_problem_detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "search_direction_becomes_too_small";
    case Ipopt::Diverging_Iterates:
      return "diverging_iterates";
    case Ipopt::User_Requested_Stop:
      return "user_requested_stop";
    case Ipopt::Feasible_Point_Found:
      return "feasible_point_found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "maximum_iterations_exceeded";
    case Ipopt::Restoration_Failed:
      return "restoration_failed";
    case Ipopt::Error_In_Step_Computation:
      return "error_in_step_computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "maximum_cpu_time_exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "not_enough_degrees_of_freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "invalid_problem_definition";
    case Ipopt::Invalid_Option:
      return "invalid_option";
    case Ipopt::Invalid_Number_Detected:
      return "invalid_number_detected";
    default:
      return "ipopt_error_" + std::to_string(static_cast<int>(status));
  }
}

NlpStatus StatusOf(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      return NlpStatus::kSolved;
    case Ipopt::Maximum_Iterations_Exceeded:
      return NlpStatus::kIterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return NlpStatus::kTimeLimit;
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::Feasible_Point_Found:
    case Ipopt::Restoration_Failed:
      return NlpStatus::kStalled;
    default:
      return NlpStatus::kFailed;
  }
}

void SetOptions(Ipopt::IpoptApplication& app, const NlpSolveOptions& options) {
  Ipopt::OptionsList& o = *app.Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");  // no banner
  o.SetStringValue("mu_strategy", "adaptive");
  o.SetNumericValue("tol", options.tolerance);
  o.SetNumericValue("acceptable_tol", options.acceptable_tolerance);
  o.SetIntegerValue("max_iter", options.max_iterations);
  o.SetNumericValue("max_cpu_time", std::max(options.max_cpu_seconds, 1e-3));
  if (options.warm_start != nullptr) {  // start near the previous optimum, multipliers kept
    o.SetStringValue("warm_start_init_point", "yes");
    o.SetNumericValue("warm_start_bound_push", 1e-6);
    o.SetNumericValue("warm_start_mult_bound_push", 1e-6);
    o.SetNumericValue("mu_init", 1e-5);
  }
}

}  // namespace

NlpResult SolveDenseNlp(DenseNlp& nlp, const NlpSolveOptions& options) {
  const std::lock_guard<std::mutex> lock(IpoptMutex());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  SetOptions(*app, options);
  NlpResult result;
  if (app->Initialize("") != Ipopt::Solve_Succeeded) {  // "": read no ipopt.opt
    result.status_name = IpoptStatusName(Ipopt::Invalid_Option);
    return result;
  }
  auto* tnlp = new DenseTnlp(nlp, options.warm_start);
  const Ipopt::SmartPtr<Ipopt::TNLP> owned(tnlp);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(owned);
  result.status = StatusOf(status);
  result.status_name = IpoptStatusName(status);
  result.iterations = IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  result.final_point = tnlp->final_point();
  if (result.final_point.x.size() == 0) result.status = NlpStatus::kFailed;  // never reached an iterate
  return result;
}

}  // namespace vsplan
