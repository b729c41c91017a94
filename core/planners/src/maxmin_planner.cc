#include "maxmin_planner.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "solver_lock.h"
#include "vsplan/core/certify/constraint_atoms.h"
#include "vsplan/core/certify/path_certificate.h"

namespace vsplan {

namespace {

using Clock = std::chrono::steady_clock;

// Interior samples of the first solve; the ends are fixed by the boundary
// conditions, so no choice of x changes the atoms there.
constexpr int kInitialSamples = 9;
constexpr int kMaxActiveSetRounds = 8;
// Atoms this far (normalized slack) above the smallest are left out of the
// first sample set.
constexpr double kSeedBand = 0.25;
// Argmins this close to an end get extra samples towards it.
constexpr double kNearEnd = 0.15;
// Weight of the pull towards the straight line (see EpigraphNlp::eval_f).
constexpr double kRegularization = 1e-3;
// Relative step of the forward differences of the Hessian.
constexpr double kHessianStep = 1e-7;
// Multipliers below this fraction of the largest are left out of the Hessian.
constexpr double kNegligibleMultiplier = 1e-6;
constexpr int kMaxIpoptIterations = 100;
// kFeasible: the epigraph variable is capped here (normalized slack), so
// Ipopt stops once every sampled atom holds with a little room.
constexpr double kFeasibleSlackCap = 0.02;
// Box on the decision variables, which keeps the NLP bounded: Euler-parameter
// coefficients (the ends have |r| = 1) and translation coefficients in units
// of the scene size.
constexpr double kRotationCoefficientBound = 3.0;
constexpr double kTranslationCoefficientBound = 4.0;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// What the NLP is about: the scene, its atoms and the path's shape. The
// decision vector y scales the free coefficients x = diag(scales) y so that
// rotation and translation coefficients are both O(1).
struct MaxMinProblem {
  const PlanningScene& scene;
  const std::vector<ConstraintAtom>& atoms;
  int rotation_degree;
  int translation_degree;
  Eigen::VectorXd scales;
  Eigen::VectorXd y_line;  // the straight line, in y

  CameraPath PathOf(const Eigen::VectorXd& y) const {
    return CameraPath::FromFreeCoefficients(scene.R_initial_desired, scene.t_initial_desired, rotation_degree,
                                            translation_degree, scales.cwiseProduct(y));
  }
};

// One epigraph constraint: slack of atom `atom` at sample `sample` >= s.
struct SamplePair {
  int sample;
  int atom;
};

// The straight line of Chesi (26) in the given degrees: the first free
// coefficient is end - start, the others zero (then the top one is zero too).
Eigen::VectorXd StraightLineFreeCoefficients(const PlanningScene& scene, int sigma, int tau) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(CameraPath::FreeCoefficientCount(sigma, tau));
  if (sigma > 1) x.head<4>() = EulerParametersOf(scene.R_initial_desired) - Eigen::Vector4d(0, 0, 0, 1);
  if (tau > 1) x.segment<3>(4 * (sigma - 1)) = scene.t_initial_desired;
  return x;
}

// The primal-dual point of a finished solve, to start the next round from:
// Ipopt's bound multipliers and the constraint multipliers of the pairs then
// present (pairs added later start at zero).
struct WarmStart {
  Eigen::VectorXd x;  // y then s
  Eigen::VectorXd z_lower, z_upper, lambda;
};

class EpigraphNlp : public Ipopt::TNLP {
 public:
  EpigraphNlp(const MaxMinProblem& problem, const std::vector<double>& samples, const std::vector<SamplePair>& pairs,
              const Eigen::VectorXd& y_start, double s_start, double s_cap)
      : problem_(problem), samples_(samples), pairs_(pairs), y_(y_start), s_start_(s_start), s_cap_(s_cap) {
    needed_.resize(samples_.size());
    for (const SamplePair& pair : pairs_) needed_[pair.sample].push_back(pair.atom);
    for (std::vector<int>& atoms : needed_) {
      std::sort(atoms.begin(), atoms.end());
      atoms.erase(std::unique(atoms.begin(), atoms.end()), atoms.end());
    }
  }

  const Eigen::VectorXd& solution() const { return y_; }
  const WarmStart& final_point() const { return final_; }
  void set_warm_start(const WarmStart* warm) { warm_ = warm; }
  void set_deadline(Clock::time_point deadline) { deadline_ = deadline; }
  double epigraph() const { return s_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Ipopt::Index>(y_.size()) + 1;
    m = static_cast<Ipopt::Index>(pairs_.size());
    nnz_jac_g = n * m;            // dense
    nnz_h_lag = n * (n - 1) / 2;  // the lower triangle of the y block
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    const int rotation_count = 4 * (problem_.rotation_degree - 1);
    for (Ipopt::Index i = 0; i + 1 < n; ++i) {
      const double bound = i < rotation_count ? kRotationCoefficientBound : kTranslationCoefficientBound;
      x_l[i] = -bound;
      x_u[i] = bound;
    }
    x_l[n - 1] = -1e19;
    x_u[n - 1] = s_cap_;
    std::fill(g_l, g_l + m, 0.0);
    std::fill(g_u, g_u + m, 1e19);
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool init_z, Ipopt::Number* z_lower,
                          Ipopt::Number* z_upper, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override {
    if (warm_ != nullptr) {
      Eigen::Map<Eigen::VectorXd>(x, n) = warm_->x;
      x[n - 1] = std::min(x[n - 1], s_cap_);
      if (init_z) {
        Eigen::Map<Eigen::VectorXd>(z_lower, n) = warm_->z_lower;
        Eigen::Map<Eigen::VectorXd>(z_upper, n) = warm_->z_upper;
      }
      if (init_lambda) {
        for (Ipopt::Index k = 0; k < m; ++k) lambda[k] = k < warm_->lambda.size() ? warm_->lambda(k) : 0.0;
      }
      return true;
    }
    for (Ipopt::Index i = 0; i + 1 < n; ++i)
      x[i] = std::clamp(y_(i), -kRotationCoefficientBound, kRotationCoefficientBound);
    for (Ipopt::Index i = 4 * (problem_.rotation_degree - 1); i + 1 < n; ++i)
      x[i] = std::clamp(y_(i), -kTranslationCoefficientBound, kTranslationCoefficientBound);
    x[n - 1] = std::min(s_start_, s_cap_);
    return true;
  }

  // -s + (kRegularization / 2) |y - y_line|^2: the max–min value is invariant
  // to reparametrizations of w that stay in the family (e.g. r0 + (r1 - r0)
  // phi(w) with phi quadratic), which leaves a flat valley of optima; the
  // small pull towards the straight line makes the optimum unique and the
  // NLP well conditioned, at a cost of at most kRegularization |dy|^2 / 2 in s.
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& objective) override {
    const Eigen::Map<const Eigen::VectorXd> y(x, n - 1);
    objective = -x[n - 1] + 0.5 * kRegularization * (y - problem_.y_line).squaredNorm();
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* gradient) override {
    const Eigen::Map<const Eigen::VectorXd> y(x, n - 1);
    Eigen::Map<Eigen::VectorXd>(gradient, n - 1) = kRegularization * (y - problem_.y_line);
    gradient[n - 1] = -1.0;
    return true;
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override {
    if (!Update(n, x, new_x)) return false;
    for (Ipopt::Index k = 0; k < m; ++k) g[k] = slack_[pairs_[k].sample](pairs_[k].atom) - x[n - 1];
    return true;
  }

  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index, Ipopt::Index* rows,
                  Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      for (Ipopt::Index k = 0, e = 0; k < m; ++k) {
        for (Ipopt::Index j = 0; j < n; ++j, ++e) {
          rows[e] = k;
          cols[e] = j;
        }
      }
      return true;
    }
    if (!Update(n, x, new_x)) return false;
    for (Ipopt::Index k = 0, e = 0; k < m; ++k) {
      const Eigen::MatrixXd& J = slack_jacobian_[pairs_[k].sample];
      for (Ipopt::Index j = 0; j + 1 < n; ++j, ++e) values[e] = J(pairs_[k].atom, j);
      values[e++] = -1.0;
    }
    return true;
  }

  // Ipopt 3.11 stops only on CPU time (max_cpu_time), which a worker that
  // shares its core overruns in wall-clock time: the solve also stops before
  // an iteration that, as long as the last one, would end past the planning
  // deadline (User_Requested_Stop, its iterate kept like
  // Maximum_CpuTime_Exceeded's). An iteration costs up to ~0.2 s at the
  // largest requests, so waiting for the deadline itself would overrun it by
  // that much.
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    const Clock::time_point now = Clock::now();
    const Clock::duration last_iteration = now - last_callback_;
    last_callback_ = now;
    return now + last_iteration < deadline_;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number* z_lower,
                         const Ipopt::Number* z_upper, Ipopt::Index m, const Ipopt::Number*,
                         const Ipopt::Number* lambda, Ipopt::Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    y_ = Eigen::Map<const Eigen::VectorXd>(x, n - 1);
    s_ = x[n - 1];
    final_.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    final_.z_lower = Eigen::Map<const Eigen::VectorXd>(z_lower, n);
    final_.z_upper = Eigen::Map<const Eigen::VectorXd>(z_upper, n);
    final_.lambda = Eigen::Map<const Eigen::VectorXd>(lambda, m);
  }

 private:
  // Normalized slacks and their y-derivatives at every sample, for x.
  bool Update(Ipopt::Index n, const Ipopt::Number* x, bool new_x) {
    const Eigen::Map<const Eigen::VectorXd> y(x, n - 1);
    if (!new_x && evaluated_ && y == evaluated_y_) return evaluation_ok_;
    evaluated_ = true;
    evaluated_y_ = y;
    evaluation_ok_ = Slacks(y, needed_, &slack_, &slack_jacobian_);
    return evaluation_ok_;
  }

  // Normalized slacks and their y-derivatives at every sample, for the atoms
  // listed per sample (only those entries of the outputs are written).
  bool Slacks(const Eigen::VectorXd& y, const std::vector<std::vector<int>>& needed,
              std::vector<Eigen::VectorXd>* slack, std::vector<Eigen::MatrixXd>* slack_jacobian) const {
    const CameraPath path = problem_.PathOf(y);
    const int atom_count = static_cast<int>(problem_.atoms.size());
    slack->resize(samples_.size());
    slack_jacobian->resize(samples_.size());
    Eigen::VectorXd values;
    Eigen::MatrixXd jacobian;
    std::vector<ConstraintAtom> subset;
    for (size_t i = 0; i < samples_.size(); ++i) {
      if (needed[i].empty()) continue;
      subset.clear();
      for (int a : needed[i]) subset.push_back(problem_.atoms[a]);
      if (!EvaluateAtoms(path, problem_.scene, subset, samples_[i], &values, &jacobian) || !values.allFinite() ||
          !jacobian.allFinite())
        return false;
      (*slack)[i].resize(atom_count);
      (*slack_jacobian)[i].resize(atom_count, jacobian.cols());
      for (size_t k = 0; k < subset.size(); ++k) {
        const int a = needed[i][k];
        (*slack)[i](a) = NormalizedSlack(subset[k], values(k));
        (*slack_jacobian)[i].row(a) = jacobian.row(k).cwiseProduct(problem_.scales.transpose()) / subset[k].reference;
      }
    }
    return true;
  }

 public:
  // The Hessian of the Lagrangian, obj_factor kRegularization I +
  // sum_k lambda_k d^2 slack_k / dy^2 (s enters linearly), with the second
  // derivatives by forward differences of the exact Jacobians. An exact
  // Hessian lets Ipopt take Newton steps; its limited-memory alternative
  // needs ~3 times the iterations here and several MUMPS solves each.
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols,
              Ipopt::Number* values) override {
    const int ny = n - 1;
    if (values == nullptr) {
      for (int i = 0, e = 0; i < ny; ++i) {
        for (int j = 0; j <= i; ++j, ++e) {
          rows[e] = i;
          cols[e] = j;
        }
      }
      return true;
    }
    if (!Update(n, x, new_x)) return false;
    Eigen::MatrixXd H = obj_factor * kRegularization * Eigen::MatrixXd::Identity(ny, ny);
    // Only the pairs whose multiplier matters: the interior point keeps the
    // others at ~mu / slack, which adds nothing the Newton step needs.
    double largest = 0.0;
    for (Ipopt::Index k = 0; k < m; ++k) largest = std::max(largest, std::abs(lambda[k]));
    std::vector<std::vector<int>> active(samples_.size());
    std::vector<Ipopt::Index> active_pairs;
    for (Ipopt::Index k = 0; k < m; ++k) {
      if (std::abs(lambda[k]) <= kNegligibleMultiplier * largest) continue;
      active[pairs_[k].sample].push_back(pairs_[k].atom);
      active_pairs.push_back(k);
    }
    std::vector<Eigen::VectorXd> slack_step;
    std::vector<Eigen::MatrixXd> jacobian_step;
    for (int j = 0; j < ny && !active_pairs.empty(); ++j) {
      Eigen::VectorXd y = evaluated_y_;
      const double h = kHessianStep * (1.0 + std::abs(y(j)));
      y(j) += h;
      if (!Slacks(y, active, &slack_step, &jacobian_step)) return false;
      for (Ipopt::Index k : active_pairs) {
        const SamplePair& pair = pairs_[k];
        H.col(j) +=
            lambda[k] *
            (jacobian_step[pair.sample].row(pair.atom) - slack_jacobian_[pair.sample].row(pair.atom)).transpose() / h;
      }
    }
    H = 0.5 * (H + H.transpose()).eval();
    for (int i = 0, e = 0; i < ny; ++i) {
      for (int j = 0; j <= i; ++j, ++e) values[e] = H(i, j);
    }
    return true;
  }

 private:
  const MaxMinProblem& problem_;
  const std::vector<double>& samples_;
  const std::vector<SamplePair>& pairs_;
  Eigen::VectorXd y_;
  const WarmStart* warm_ = nullptr;
  Clock::time_point deadline_ = Clock::time_point::max();
  Clock::time_point last_callback_ = Clock::now();  // Ipopt's setup counts as the first iteration
  WarmStart final_;
  double s_start_;
  double s_cap_;
  double s_ = 0.0;
  bool evaluated_ = false;
  bool evaluation_ok_ = false;
  Eigen::VectorXd evaluated_y_;
  std::vector<std::vector<int>> needed_;  // per sample, the atoms of its pairs
  std::vector<Eigen::VectorXd> slack_;
  std::vector<Eigen::MatrixXd> slack_jacobian_;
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
    case Ipopt::Insufficient_Memory:
      return "insufficient_memory";
    default:
      return "ipopt_error_" + std::to_string(static_cast<int>(status));
  }
}

// True for the statuses after which the final point is a usable iterate.
bool IsUsable(Ipopt::ApplicationReturnStatus status) {
  return status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level ||
         status == Ipopt::Maximum_Iterations_Exceeded || status == Ipopt::Maximum_CpuTime_Exceeded ||
         status == Ipopt::User_Requested_Stop || status == Ipopt::Search_Direction_Becomes_Too_Small ||
         status == Ipopt::Feasible_Point_Found || status == Ipopt::Restoration_Failed;
}

struct SolveOutcome {
  Ipopt::ApplicationReturnStatus status;
  int iterations;
};

SolveOutcome SolveEpigraph(EpigraphNlp* nlp, double cpu_seconds, bool warm) {
  const std::lock_guard<std::mutex> lock(IpoptMutex());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetNumericValue("tol", 1e-6);
  app->Options()->SetNumericValue("acceptable_tol", 1e-4);
  app->Options()->SetIntegerValue("max_iter", kMaxIpoptIterations);
  app->Options()->SetNumericValue("max_cpu_time", std::max(cpu_seconds, 1e-3));
  if (warm) {  // a round after the first: start near the previous optimum
    app->Options()->SetStringValue("warm_start_init_point", "yes");
    app->Options()->SetNumericValue("warm_start_bound_push", 1e-6);
    app->Options()->SetNumericValue("warm_start_mult_bound_push", 1e-6);
    app->Options()->SetNumericValue("mu_init", 1e-5);
  }
  if (app->Initialize("") != Ipopt::Solve_Succeeded) return {Ipopt::Invalid_Option, 0};  // "" = no ipopt.opt
  Ipopt::SmartPtr<Ipopt::TNLP> owned(nlp);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(owned);
  const int iterations = IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  return {status, iterations};
}

// The outer (active-set) loop over the sample set.
class MaxMinSearch {
 public:
  MaxMinSearch(const MaxMinProblem& problem, const PlannerOptions& options, Clock::time_point start)
      : problem_(problem), options_(options), start_(start) {}

  // Runs until the continuous minimum matches the sampled one; fills plan.
  void Run(Eigen::VectorXd y, Plan* plan) {
    const double s_cap = SlackCap(problem_.PathOf(y));
    SeedSamples(problem_.PathOf(y), s_cap);
    WarmStart warm;
    for (int round = 0; round < kMaxActiveSetRounds; ++round) {
      const double remaining_s = (options_.time_limit_ms - MillisecondsSince(start_)) / 1000.0;
      if (remaining_s <= 0.0) {
        timed_out_ = true;
        break;
      }
      auto* nlp = new EpigraphNlp(problem_, samples_, pairs_, y, StartingSlack(y), s_cap);
      Ipopt::SmartPtr<Ipopt::TNLP> keep(nlp);  // the application shares ownership
      if (round > 0) nlp->set_warm_start(&warm);
      nlp->set_deadline(start_ + std::chrono::microseconds(static_cast<long long>(options_.time_limit_ms * 1e3)));
      const SolveOutcome outcome = SolveEpigraph(nlp, remaining_s, round > 0);
      plan->solver.iterations += outcome.iterations;
      plan->solver.solves += 1;
      plan->solver.status = IpoptStatusName(outcome.status);
      if (outcome.status == Ipopt::Maximum_CpuTime_Exceeded || outcome.status == Ipopt::User_Requested_Stop)
        timed_out_ = true;
      if (!IsUsable(outcome.status)) {
        failed_ = true;
        break;
      }
      y = nlp->solution();
      warm = nlp->final_point();
      const bool converged = Offer(y, nlp->epigraph());
      if (converged || timed_out_) break;
      if (options_.objective == PlannerObjective::kFeasible && best_certificate_.certified) break;
    }
  }

  bool failed() const { return failed_ && !has_best_; }
  bool timed_out() const { return timed_out_; }
  bool has_best() const { return has_best_; }
  const Eigen::VectorXd& best_y() const { return best_y_; }

 private:
  int AddSample(double w) {
    samples_.push_back(w);
    return static_cast<int>(samples_.size()) - 1;
  }

  // The ends are fixed by the boundary conditions: no path has a larger
  // max–min value than the smallest slack there, and for kFeasible a little
  // room is enough.
  double SlackCap(const CameraPath& path) const {
    double cap = options_.objective == PlannerObjective::kFeasible ? kFeasibleSlackCap : 1e19;
    for (double w : {0.0, 1.0}) {
      Eigen::VectorXd values;
      EvaluateAtoms(path, problem_.scene, problem_.atoms, w, &values);
      for (size_t a = 0; a < problem_.atoms.size(); ++a)
        cap = std::min(cap, NormalizedSlack(problem_.atoms[a], values(a)));
    }
    return cap;
  }

  // The first sample set: each atom at its continuous argmin on the start
  // path, and on a uniform grid wherever it is within kSeedBand of the
  // smallest slack or the cap (the others are far from binding; the
  // active-set loop adds them back if they come to bind).
  void SeedSamples(const CameraPath& path, double s_cap) {
    const PathCertificate certificate = CertifyPath(path, problem_.scene, problem_.atoms);
    for (size_t a = 0; a < certificate.minima.size(); ++a) {
      const double w = certificate.minima[a].w;
      if (w > 0.0 && w < 1.0) pairs_.push_back({AddSample(w), static_cast<int>(a)});
    }
    const double band = std::min(s_cap, certificate.smallest_slack()) + kSeedBand;
    for (int i = 1; i <= kInitialSamples; ++i) {
      const double w = static_cast<double>(i) / (kInitialSamples + 1);
      Eigen::VectorXd values;
      EvaluateAtoms(path, problem_.scene, problem_.atoms, w, &values);
      const int sample = AddSample(w);
      for (size_t a = 0; a < problem_.atoms.size(); ++a) {
        if (NormalizedSlack(problem_.atoms[a], values(a)) < band) pairs_.push_back({sample, static_cast<int>(a)});
      }
    }
  }

  double StartingSlack(const Eigen::VectorXd& y) const {
    const CameraPath path = problem_.PathOf(y);
    double smallest = std::numeric_limits<double>::infinity();
    for (double w : samples_) {
      Eigen::VectorXd values;
      EvaluateAtoms(path, problem_.scene, problem_.atoms, w, &values);
      for (size_t a = 0; a < problem_.atoms.size(); ++a)
        smallest = std::min(smallest, NormalizedSlack(problem_.atoms[a], values(a)));
    }
    return std::isfinite(smallest) ? smallest - 0.01 : -1.0;
  }

  // Certifies the solution; keeps the best; adds the argmin of every atom
  // whose continuous minimum is below the epigraph. True when none is.
  bool Offer(const Eigen::VectorXd& y, double epigraph) {
    const PathCertificate certificate = CertifyPath(problem_.PathOf(y), problem_.scene, problem_.atoms);
    if (!has_best_ || Better(certificate, best_certificate_)) {
      has_best_ = true;
      best_y_ = y;
      best_certificate_ = certificate;
    }
    bool converged = true;
    for (size_t a = 0; a < certificate.minima.size(); ++a) {
      const ConstraintMinimum& m = certificate.minima[a];
      if (m.slack() >= epigraph - kMaxMinTolerance) continue;
      converged = false;
      for (double w : RefinementSamples(m.w)) pairs_.push_back({AddSample(w), static_cast<int>(a)});
    }
    return converged;
  }

  // The argmin itself and, near an end (where an atom fixed by the boundary
  // condition creeps towards its end value), points geometrically closer to
  // that end, so that one round captures the atom's shape there.
  static std::vector<double> RefinementSamples(double w) {
    if (w > kNearEnd && w < 1.0 - kNearEnd) return {w};
    const double end = w <= kNearEnd ? 0.0 : 1.0;
    std::vector<double> samples;
    for (double factor : {1.0, 0.5, 0.25, 0.1}) samples.push_back(end + factor * (w - end));
    return samples;
  }

  static bool Better(const PathCertificate& a, const PathCertificate& b) {
    if (a.certified != b.certified) return a.certified;
    return a.smallest_slack() > b.smallest_slack();
  }

  const MaxMinProblem& problem_;
  const PlannerOptions& options_;
  Clock::time_point start_;
  std::vector<double> samples_;
  std::vector<SamplePair> pairs_;
  bool failed_ = false;
  bool timed_out_ = false;
  bool has_best_ = false;
  Eigen::VectorXd best_y_;
  PathCertificate best_certificate_;
};

Eigen::VectorXd VariableScales(const PlanningScene& scene, int sigma, int tau) {
  Eigen::VectorXd scales = Eigen::VectorXd::Ones(CameraPath::FreeCoefficientCount(sigma, tau));
  const double translation_scale = std::max(scene.t_initial_desired.norm(), scene.depth_scale);
  scales.tail(3 * (tau - 1)).setConstant(translation_scale);
  return scales;
}

void Finish(const CameraPath& path, const MaxMinProblem& problem, Clock::time_point start, Plan* plan) {
  const Clock::time_point certification_start = Clock::now();
  plan->certificate = CertifyPath(path, problem.scene, problem.atoms);
  plan->certification_ms = MillisecondsSince(certification_start);
  plan->path = path;
  plan->planning_ms = MillisecondsSince(start) - plan->certification_ms;
  plan->status = plan->certificate.certified ? PlanStatus::kCertified : PlanStatus::kInfeasible;
}

}  // namespace

Result<Plan> PlanMaxMin(const PlanningScene& scene, const PlanConstraints& constraints, const PlannerOptions& options) {
  const Clock::time_point start = Clock::now();
  const std::vector<ConstraintAtom> atoms = BuildConstraintAtoms(scene, constraints);
  // A pure rotation keeps the camera centre where it is.
  const int tau = scene.bearing_only ? 1 : options.translation_degree;
  MaxMinProblem problem{scene,
                        atoms,
                        options.rotation_degree,
                        tau,
                        VariableScales(scene, options.rotation_degree, tau),
                        Eigen::VectorXd()};
  Plan plan;
  plan.method = PlannerMethod::kMaxMin;
  plan.solver.name = "ipopt";
  plan.solver.status = "not_run";
  const Eigen::VectorXd x_line = StraightLineFreeCoefficients(scene, options.rotation_degree, tau);
  const Eigen::VectorXd y_line = x_line.cwiseQuotient(problem.scales);
  problem.y_line = y_line;
  const CameraPath line = problem.PathOf(y_line);
  if (options.objective == PlannerObjective::kFeasible && CertifyPath(line, scene, atoms).certified) {
    Finish(line, problem, start, &plan);
    return plan;
  }
  if (x_line.size() == 0) {  // nothing to optimize: the straight line is the only path
    Finish(line, problem, start, &plan);
    return plan;
  }
  MaxMinSearch search(problem, options, start);
  search.Run(y_line, &plan);
  if (search.failed()) {
    plan.status = PlanStatus::kSolverFailed;
    plan.planning_ms = MillisecondsSince(start);
    return plan;
  }
  // Without a finished solve (the time ran out first) the straight line is
  // the best path known.
  Finish(search.has_best() ? problem.PathOf(search.best_y()) : line, problem, start, &plan);
  if (!plan.certificate.certified && search.timed_out()) plan.status = PlanStatus::kTimeLimit;
  return plan;
}

}  // namespace vsplan
