#include "qp_banded.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "vsplan/core/base/result.h"

namespace vsplan::internal {

BandedSymmetricMatrix::BandedSymmetricMatrix(int size, int bandwidth)
    : size_(size), bandwidth_(std::max(0, std::min(bandwidth, size - 1))), band_(size * (bandwidth_ + 1), 0.0) {}

void BandedSymmetricMatrix::SetZero() { std::fill(band_.begin(), band_.end(), 0.0); }

double& BandedSymmetricMatrix::At(int i, int j) {
  VSPLAN_CHECK(i >= j && i - j <= bandwidth_ && i < size_ && j >= 0);
  return band_[i * (bandwidth_ + 1) + (i - j)];
}

double BandedSymmetricMatrix::At(int i, int j) const {
  VSPLAN_CHECK(i >= j && i - j <= bandwidth_ && i < size_ && j >= 0);
  return band_[i * (bandwidth_ + 1) + (i - j)];
}

Eigen::VectorXd BandedSymmetricMatrix::Multiply(const Eigen::VectorXd& x) const {
  VSPLAN_CHECK(x.size() == size_);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(size_);
  for (int i = 0; i < size_; ++i) {
    y(i) += At(i, i) * x(i);
    for (int j = std::max(0, i - bandwidth_); j < i; ++j) {
      y(i) += At(i, j) * x(j);
      y(j) += At(i, j) * x(i);
    }
  }
  return y;
}

void SparseRows::Multiply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const {
  for (int r = 0; r < size(); ++r) {
    double sum = 0.0;
    for (int k = row_start[r]; k < row_start[r + 1]; ++k) sum += values[k] * x(columns[k]);
    (*y)(r) = sum;
  }
}

void SparseRows::AddTransposeMultiply(const Eigen::VectorXd& z, Eigen::VectorXd* y) const {
  for (int r = 0; r < size(); ++r)
    for (int k = row_start[r]; k < row_start[r + 1]; ++k) (*y)(columns[k]) += values[k] * z(r);
}

bool BandedSymmetricMatrix::FactorizeCholesky() {
  const int b = bandwidth_;
  for (int j = 0; j < size_; ++j) {
    double pivot = At(j, j);
    for (int k = std::max(0, j - b); k < j; ++k) pivot -= At(j, k) * At(j, k);
    if (!(pivot > 0.0)) return false;
    const double diagonal = std::sqrt(pivot);
    At(j, j) = diagonal;
    for (int i = j + 1; i <= std::min(size_ - 1, j + b); ++i) {
      double sum = At(i, j);
      for (int k = std::max(0, i - b); k < j; ++k) sum -= At(i, k) * At(j, k);
      At(i, j) = sum / diagonal;
    }
  }
  return true;
}

void BandedSymmetricMatrix::SolveInPlace(Eigen::VectorXd* rhs) const {
  Eigen::VectorXd& x = *rhs;
  VSPLAN_CHECK(x.size() == size_);
  for (int i = 0; i < size_; ++i) {
    for (int k = std::max(0, i - bandwidth_); k < i; ++k) x(i) -= At(i, k) * x(k);
    x(i) /= At(i, i);
  }
  for (int i = size_ - 1; i >= 0; --i) {
    for (int k = i + 1; k <= std::min(size_ - 1, i + bandwidth_); ++k) x(i) -= At(k, i) * x(k);
    x(i) /= At(i, i);
  }
}

std::string_view BandedQpStatusName(BandedQpStatus status) {
  switch (status) {
    case BandedQpStatus::kOptimal:
      return "optimal";
    case BandedQpStatus::kMaxIterations:
      return "max_iterations";
    case BandedQpStatus::kNumericalError:
      return "numerical_error";
    case BandedQpStatus::kTimeLimit:
      return "time_limit";
  }
  return "unknown";
}

namespace {

// Fraction of the step to the boundary of the positive orthant (Nocedal–Wright
// (16.66)); 0.995 keeps the iterates strictly interior.
constexpr double kFractionToBoundary = 0.995;
// Steps are shortened until every complementarity product stays above this
// fraction of their average (the wide neighbourhood N_-inf(gamma) of
// Nocedal–Wright §14.1), which keeps Mehrotra's steps from jumping between
// the vertices of the elastic penalty.
constexpr double kNeighbourhood = 1e-3;
// After a step shorter than kShortStep the next one centres at least by
// kSafeCentring: Mehrotra's heuristic alone can cycle on the elastic form.
constexpr double kShortStep = 0.1;
constexpr double kSafeCentring = 0.5;
// A row is broken when its elastic variable exceeds this (unit-norm rows:
// units of x).
constexpr double kElasticTolerance = 1e-8;
constexpr double kPenaltyGrowth = 100.0;
// The dual residual is at its rounding level within this many ulps.
constexpr double kRoundingLevel = 100.0 * std::numeric_limits<double>::epsilon();
// Iterative refinement of each Newton solve against the factored operator.
constexpr int kRefinementSteps = 2;

// Visits the entries of row r: f(column, value).
template <class F>
void ForRow(const SparseRows& rows, int r, F f) {
  for (int k = rows.row_start[r]; k < rows.row_start[r + 1]; ++k) f(rows.columns[k], rows.values[k]);
}

// Adds weight * a a^T of row r of `rows` to the band of M.
void AddOuterProduct(const SparseRows& rows, int r, double weight, BandedSymmetricMatrix* M) {
  for (int k = rows.row_start[r]; k < rows.row_start[r + 1]; ++k)
    for (int l = rows.row_start[r]; l < rows.row_start[r + 1]; ++l)
      if (rows.columns[k] >= rows.columns[l])
        M->At(rows.columns[k], rows.columns[l]) += weight * rows.values[k] * rows.values[l];
}

void CheckBand(const SparseRows& rows, int n, int bandwidth) {
  VSPLAN_CHECK(static_cast<int>(rows.row_start.size()) == rows.size() + 1);
  VSPLAN_CHECK(static_cast<int>(rows.penalty_weight.size()) == rows.size());
  for (int r = 0; r < rows.size(); ++r) {
    int lowest = n, highest = -1;
    ForRow(rows, r, [&](int column, double) {
      VSPLAN_CHECK(column >= 0 && column < n);
      lowest = std::min(lowest, column);
      highest = std::max(highest, column);
    });
    VSPLAN_CHECK(highest - lowest <= bandwidth);
  }
}

// The problem with unit-norm constraint rows and the objective scaled by
// objective_scale so that the multipliers are about 1 (then the penalty and
// the tolerances mean the same on every problem). The scale is the larger of
// two estimates of the multipliers: the objective gradient at the start, and
// the multipliers of the cheapest correction of the broken rows, c v+ for
// x = x0 + c H^-1 A^T v+ (v+ the violations at x0, c removing them). With the
// PBVS cost the Hessian's diagonal is ~1e8 times its smooth eigenvalues, so
// scaling by the diagonal would leave multipliers of 1e-9.
class ScaledProblem {
 public:
  ScaledProblem(const BandedQp& qp, const Eigen::VectorXd& x_start)
      : n_(qp.variables), residuals_(qp.residuals), constraints_(qp.constraints), hessian_(qp.variables, qp.bandwidth) {
    CheckBand(qp.residuals, n_, qp.bandwidth);
    CheckBand(qp.constraints, n_, qp.bandwidth);
    VSPLAN_CHECK(x_start.size() == n_);
    residual_work_.resize(residuals_.size());
    NormalizeConstraints();
    for (int r = 0; r < residuals_.size(); ++r) AddOuterProduct(residuals_, r, 1.0, &hessian_);
    BandedSymmetricMatrix factor = hessian_;
    factorizable_ = factor.FactorizeCholesky();
    if (!factorizable_) return;
    objective_scale_ = 1.0 / MultiplierScale(factor, x_start);
    for (int i = 0; i < n_; ++i)
      for (int j = std::max(0, i - hessian_.bandwidth()); j <= i; ++j) hessian_.At(i, j) *= objective_scale_;
  }

  int n() const { return n_; }
  int m() const { return constraints_.size(); }
  bool factorizable() const { return factorizable_; }
  double objective_scale() const { return objective_scale_; }
  const SparseRows& constraints() const { return constraints_; }  // unit-norm rows
  const Eigen::VectorXd& b() const { return b_; }
  const Eigen::VectorXd& row_norm() const { return row_norm_; }
  const Eigen::VectorXd& penalty_weight() const { return penalty_weight_; }
  const BandedSymmetricMatrix& hessian() const { return hessian_; }  // scaled J^T J

  // out = scale J^T (J x - d), the objective gradient in factored form.
  void Gradient(const Eigen::VectorXd& x, Eigen::VectorXd* out) const {
    residuals_.Multiply(x, &residual_work_);
    residual_work_ -= Eigen::Map<const Eigen::VectorXd>(residuals_.rhs.data(), residuals_.size());
    residual_work_ *= objective_scale_;
    out->setZero();
    residuals_.AddTransposeMultiply(residual_work_, out);
  }
  // out = scale |J|^T (|J| |x| + |d|) + |A|^T |lambda|: what the entries of
  // the dual residual are made of, the scale of their rounding.
  void GradientRoundingLevel(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, Eigen::VectorXd* out) const {
    out->setZero();
    for (int r = 0; r < residuals_.size(); ++r) {
      double size = std::abs(residuals_.rhs[r]);
      ForRow(residuals_, r, [&](int column, double value) { size += std::abs(value * x(column)); });
      ForRow(residuals_, r,
             [&](int column, double value) { (*out)(column) += objective_scale_ * std::abs(value) * size; });
    }
    for (int r = 0; r < m(); ++r)
      ForRow(constraints_, r, [&](int column, double value) { (*out)(column) += std::abs(value * lambda(r)); });
  }
  // out = scale J^T J v.
  void HessianTimes(const Eigen::VectorXd& v, Eigen::VectorXd* out) const {
    residuals_.Multiply(v, &residual_work_);
    residual_work_ *= objective_scale_;
    out->setZero();
    residuals_.AddTransposeMultiply(residual_work_, out);
  }

 private:
  void NormalizeConstraints() {
    const int m = constraints_.size();
    row_norm_.resize(m);
    b_.resize(m);
    penalty_weight_ = Eigen::Map<const Eigen::VectorXd>(constraints_.penalty_weight.data(), m);
    for (int r = 0; r < m; ++r) {
      double norm2 = 0.0;
      ForRow(constraints_, r, [&](int, double value) { norm2 += value * value; });
      VSPLAN_CHECK(norm2 > 0.0 && penalty_weight_(r) > 0.0);
      row_norm_(r) = std::sqrt(norm2);
      for (int k = constraints_.row_start[r]; k < constraints_.row_start[r + 1]; ++k)
        constraints_.values[k] /= row_norm_(r);
      b_(r) = constraints_.rhs[r] / row_norm_(r);
    }
  }

  double MultiplierScale(const BandedSymmetricMatrix& factor, const Eigen::VectorXd& x_start) const {
    Eigen::VectorXd gradient(n_);
    Gradient(x_start, &gradient);  // objective_scale_ is still 1
    double scale = n_ ? gradient.cwiseAbs().maxCoeff() : 0.0;
    Eigen::VectorXd violation(m());
    constraints_.Multiply(x_start, &violation);
    violation = (violation - b_).cwiseMax(0.0);
    if (m() > 0 && violation.maxCoeff() > 0.0) {
      Eigen::VectorXd direction = Eigen::VectorXd::Zero(n_);
      constraints_.AddTransposeMultiply(violation, &direction);
      factor.SolveInPlace(&direction);
      Eigen::VectorXd change(m());
      constraints_.Multiply(direction, &change);
      const double reach = change.cwiseAbs().maxCoeff();
      if (reach > 0.0) scale = std::max(scale, violation.maxCoeff() * violation.maxCoeff() / reach);
    }
    // Zero only when x0 is feasible and stationary: any scale will do.
    return scale > 0.0 ? scale : 1.0;
  }

  int n_;
  const SparseRows& residuals_;
  SparseRows constraints_;
  Eigen::VectorXd b_, row_norm_, penalty_weight_;
  BandedSymmetricMatrix hessian_;
  double objective_scale_ = 1.0;
  bool factorizable_ = false;
  mutable Eigen::VectorXd residual_work_;
};

// The iterate: primal x, elastic e, slack w; multipliers lambda (rows) and
// nu (e >= 0). Directions have the same shape.
struct Iterate {
  Eigen::VectorXd x, e, w, lambda, nu;
  void Resize(int n, int m) {
    x.resize(n);
    for (Eigen::VectorXd* v : {&e, &w, &lambda, &nu}) v->resize(m);
  }
};

// Mehrotra's predictor–corrector on the elastic QP, with every work vector
// allocated once. Newton system (Nocedal–Wright (16.58) with the elastic
// part): eliminating w, e and nu leaves
//   (H + A^T E^-1 A) dx = -r_d - A^T E^-1 r~,   E = e / nu + w / lambda,
//   r~ = r_p + (r_c2 + e r_e) / nu - r_c1 / lambda,   dlambda = E^-1 (A dx + r~),
// with r_d = H x + g + A^T lambda, r_p = A x - e + w - b,
// r_e = penalty - lambda - nu and the complementarity targets r_c1 (lambda w),
// r_c2 (nu e).
class InteriorPoint {
 public:
  InteriorPoint(const ScaledProblem& p, double penalty)
      : p_(p), A_(p.constraints()), penalty_(penalty * p.penalty_weight()), K_(p.n(), p.hessian().bandwidth()) {
    it_.Resize(p.n(), p.m());
    affine_.Resize(p.n(), p.m());
    step_.Resize(p.n(), p.m());
    for (Eigen::VectorXd* v : {&rp_, &re_, &inverse_E_, &r_tilde_, &rc1_, &rc2_, &row_work_}) v->resize(p.m());
    for (Eigen::VectorXd* v : {&rd_, &rhs_, &column_work_, &correction_}) v->resize(p.n());
  }

  const Iterate& iterate() const { return it_; }

  // The start from x0 (Nocedal–Wright §16.6 shifts the slacks the same way):
  // a satisfied row gets slack -violation + small, a broken one elastic
  // 2 violation and slack violation, so both linear residuals vanish; the
  // multipliers mu0 / slack keep the dual residual at the size of the
  // gradient. The neighbourhood is widened, if need be, to contain the start.
  void Start(const Eigen::VectorXd& x0, double mu0) {
    it_.x = x0;
    A_.Multiply(x0, &row_work_);
    for (int i = 0; i < p_.m(); ++i) {
      const double violation = row_work_(i) - p_.b()(i);
      const double small = std::max(mu0 / penalty_(i), 1e-12);
      it_.w(i) = violation <= 0.0 ? small - violation : violation;
      it_.e(i) = violation <= 0.0 ? small : violation + it_.w(i);
      it_.lambda(i) = std::min(mu0 / it_.w(i), 0.5 * penalty_(i));
      it_.nu(i) = penalty_(i) - it_.lambda(i);
    }
    for (Eigen::VectorXd* v : {&step_.x, &step_.e, &step_.w, &step_.lambda, &step_.nu}) v->setZero();
    const auto [smallest, average] = Products(step_, 0.0);
    neighbourhood_ = std::min(kNeighbourhood, 0.5 * smallest / average);
    last_step_ = 1.0;
  }

  BandedQpStatus Run(const BandedQpSettings& settings, int* iterations) {
    for (int k = 0; k < settings.max_iterations; ++k) {
      ComputeResiduals();
      if (Converged(settings.tolerance)) return BandedQpStatus::kOptimal;
      if (settings.deadline && std::chrono::steady_clock::now() > *settings.deadline) return BandedQpStatus::kTimeLimit;
      if (!FactorizeNewtonMatrix()) return BandedQpStatus::kNumericalError;
      rc1_ = it_.lambda.cwiseProduct(it_.w);
      rc2_ = it_.nu.cwiseProduct(it_.e);
      SolveDirection(&affine_);  // predictor (affine scaling)
      const double mu_affine = Products(affine_, MaxStep(affine_)).second;
      double sigma = std::pow(std::min(1.0, mu_affine / mu_), 3.0);
      if (last_step_ < kShortStep) sigma = std::max(sigma, kSafeCentring);
      rc1_.array() += affine_.lambda.array() * affine_.w.array() - sigma * mu_;
      rc2_.array() += affine_.nu.array() * affine_.e.array() - sigma * mu_;
      SolveDirection(&step_);  // corrector with centring
      if (!step_.x.allFinite()) return BandedQpStatus::kNumericalError;
      last_step_ = CentredStep(std::min(1.0, kFractionToBoundary * MaxStep(step_)));
      if (!(last_step_ > 0.0)) return BandedQpStatus::kNumericalError;
      Advance(last_step_);
      ++*iterations;
    }
    return BandedQpStatus::kMaxIterations;
  }

 private:
  void ComputeResiduals() {
    p_.Gradient(it_.x, &rd_);
    A_.AddTransposeMultiply(it_.lambda, &rd_);
    A_.Multiply(it_.x, &rp_);
    rp_ += it_.w - it_.e - p_.b();
    re_ = penalty_ - it_.lambda - it_.nu;
    mu_ = (it_.lambda.dot(it_.w) + it_.nu.dot(it_.e)) / (2.0 * p_.m());
  }

  // The scaled residuals below the tolerance; the dual one relative to the
  // size of A^T lambda (the multipliers are O(1) by the scaling), plus its
  // rounding level: r = J x - d is exact only to eps (|J| |x| + |d|), and
  // J^T spreads that noise over the rough components of x, where the
  // curvature is ~1e8 times the smooth one and the noise harmless.
  bool Converged(double tolerance) {
    if (mu_ > tolerance) return false;
    if (re_.cwiseAbs().maxCoeff() > tolerance * penalty_.maxCoeff()) return false;
    if (rp_.cwiseAbs().maxCoeff() > tolerance * (1.0 + p_.b().cwiseAbs().maxCoeff())) return false;
    if (p_.n() == 0) return true;
    column_work_.setZero();
    A_.AddTransposeMultiply(it_.lambda, &column_work_);
    const double allowed = tolerance * (1.0 + column_work_.cwiseAbs().maxCoeff());
    if (rd_.cwiseAbs().maxCoeff() <= allowed) return true;
    p_.GradientRoundingLevel(it_.x, it_.lambda, &column_work_);
    return (rd_.cwiseAbs().array() <= allowed + kRoundingLevel * column_work_.array()).all();
  }

  // K = H + A^T E^-1 A, with a growing diagonal shift if the factorization
  // breaks down.
  bool FactorizeNewtonMatrix() {
    inverse_E_ = (it_.e.array() / it_.nu.array() + it_.w.array() / it_.lambda.array()).inverse().matrix();
    double regularization = 0.0;
    for (int attempt = 0; attempt < 6; ++attempt) {
      K_ = p_.hessian();
      for (int r = 0; r < p_.m(); ++r) AddOuterProduct(A_, r, inverse_E_(r), &K_);
      for (int i = 0; i < p_.n(); ++i) K_.At(i, i) *= 1.0 + regularization;
      if (K_.FactorizeCholesky()) return true;
      regularization = regularization == 0.0 ? 1e-14 : regularization * 100.0;
    }
    return false;
  }

  // (H + A^T E^-1 A) v, with H in factored form.
  void NewtonTimes(const Eigen::VectorXd& v, Eigen::VectorXd* out) {
    p_.HessianTimes(v, out);
    A_.Multiply(v, &row_work_);
    row_work_ = row_work_.cwiseProduct(inverse_E_);
    A_.AddTransposeMultiply(row_work_, out);
  }

  void SolveDirection(Iterate* d) {
    r_tilde_ = (rp_.array() + (rc2_.array() + it_.e.array() * re_.array()) / it_.nu.array() -
                rc1_.array() / it_.lambda.array())
                   .matrix();
    rhs_ = -rd_;
    row_work_ = -inverse_E_.cwiseProduct(r_tilde_);
    A_.AddTransposeMultiply(row_work_, &rhs_);
    d->x = rhs_;
    K_.SolveInPlace(&d->x);
    for (int refinement = 0; refinement < kRefinementSteps; ++refinement) {
      NewtonTimes(d->x, &column_work_);
      correction_ = rhs_ - column_work_;
      K_.SolveInPlace(&correction_);
      d->x += correction_;
    }
    A_.Multiply(d->x, &row_work_);
    d->lambda = (inverse_E_.array() * (row_work_.array() + r_tilde_.array())).matrix();
    d->nu = re_ - d->lambda;
    d->w = (-(rc1_.array() + it_.w.array() * d->lambda.array()) / it_.lambda.array()).matrix();
    d->e = (-(rc2_.array() + it_.e.array() * d->nu.array()) / it_.nu.array()).matrix();
  }

  static double MaxStep(const Eigen::VectorXd& v, const Eigen::VectorXd& dv, double step) {
    for (int i = 0; i < v.size(); ++i)
      if (dv(i) < 0.0) step = std::min(step, -v(i) / dv(i));
    return step;
  }

  double MaxStep(const Iterate& d) const {
    double step = MaxStep(it_.w, d.w, 1.0);
    step = MaxStep(it_.e, d.e, step);
    step = MaxStep(it_.lambda, d.lambda, step);
    return MaxStep(it_.nu, d.nu, step);
  }

  // The smallest and the average complementarity product after a step.
  std::pair<double, double> Products(const Iterate& d, double step) const {
    double smallest = std::numeric_limits<double>::infinity(), sum = 0.0;
    for (int i = 0; i < p_.m(); ++i) {
      const double a = (it_.lambda(i) + step * d.lambda(i)) * (it_.w(i) + step * d.w(i));
      const double b = (it_.nu(i) + step * d.nu(i)) * (it_.e(i) + step * d.e(i));
      smallest = std::min({smallest, a, b});
      sum += a + b;
    }
    return {smallest, sum / (2.0 * p_.m())};
  }

  // The longest step <= `step` (shortened by 0.9 at a time, at most 40
  // times) that stays in the neighbourhood.
  double CentredStep(double step) const {
    for (int attempt = 0; attempt < 40; ++attempt, step *= 0.9) {
      const auto [smallest, average] = Products(step_, step);
      if (smallest >= neighbourhood_ * average) return step;
    }
    return step;
  }

  void Advance(double length) {
    it_.x += length * step_.x;
    it_.e += length * step_.e;
    it_.w += length * step_.w;
    it_.lambda += length * step_.lambda;
    it_.nu += length * step_.nu;
  }

  const ScaledProblem& p_;
  const SparseRows& A_;
  Eigen::VectorXd penalty_;  // per row
  Iterate it_, affine_, step_;
  Eigen::VectorXd rd_, rp_, re_, inverse_E_, r_tilde_, rc1_, rc2_, row_work_, rhs_, column_work_, correction_;
  double mu_ = 0.0;
  double neighbourhood_ = kNeighbourhood;
  double last_step_ = 1.0;
  BandedSymmetricMatrix K_;
};

// Without constraints the problem is J^T J x = J^T d (refined once).
BandedQpSolution SolveUnconstrained(const ScaledProblem& p, const BandedQp& qp) {
  BandedQpSolution solution;
  solution.solves = 1;
  BandedSymmetricMatrix factor = p.hessian();
  if (!factor.FactorizeCholesky()) return solution;
  Eigen::VectorXd gradient(p.n()), correction(p.n());
  solution.x = Eigen::VectorXd::Zero(p.n());
  for (int refinement = 0; refinement <= kRefinementSteps; ++refinement) {
    p.Gradient(solution.x, &gradient);
    correction = -gradient;
    factor.SolveInPlace(&correction);
    solution.x += correction;
  }
  solution.status = BandedQpStatus::kOptimal;
  solution.elastic = solution.multipliers = Eigen::VectorXd::Zero(qp.constraints.size());
  return solution;
}

}  // namespace

BandedQpSolution SolveBandedQp(const BandedQp& qp, const Eigen::VectorXd& x_start, const BandedQpSettings& settings) {
  const ScaledProblem p(qp, x_start);
  if (!p.factorizable()) {
    BandedQpSolution failed;
    failed.x = x_start;
    return failed;  // kNumericalError: J does not have full column rank
  }
  if (p.m() == 0) return SolveUnconstrained(p, qp);
  BandedQpSolution solution;
  double penalty = settings.initial_penalty;
  Eigen::VectorXd x = x_start;
  std::optional<InteriorPoint> ipm;
  Iterate accepted;
  for (int level = 0; level <= settings.max_penalty_increases; ++level) {
    ipm.emplace(p, penalty);
    ipm->Start(x, settings.initial_complementarity);
    const BandedQpStatus status = ipm->Run(settings, &solution.iterations);
    ++solution.solves;
    // A higher penalty that does not converge keeps the lower one's answer.
    if (level > 0 && status != BandedQpStatus::kOptimal) break;
    solution.status = status;
    accepted = ipm->iterate();
    x = accepted.x;
    if (status != BandedQpStatus::kOptimal || ipm->iterate().e.maxCoeff() <= kElasticTolerance) break;
    // A multiplier reached the penalty: either the rows cannot hold, or the
    // penalty is below the multipliers of the feasible solution.
    penalty *= kPenaltyGrowth;
  }
  solution.x = accepted.x;
  solution.elastic = accepted.e.cwiseProduct(p.row_norm());
  solution.broken_rows = static_cast<int>((accepted.e.array() > kElasticTolerance).count());
  solution.multipliers = accepted.lambda.cwiseQuotient(p.row_norm()) / p.objective_scale();
  return solution;
}

}  // namespace vsplan::internal
