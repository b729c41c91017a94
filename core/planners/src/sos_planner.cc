#include "sos_planner.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "elapsed_time.h"
#include "sos_csdp.h"
#include "sos_program.h"
#include "vsplan/core/certify/constraint_atoms.h"
#include "vsplan/core/certify/path_certificate.h"
#include "vsplan/core/path/camera_path.h"

namespace vsplan {

namespace {

using sos_internal::AffinePolynomial;
using sos_internal::Fixed;
using sos_internal::SosConstraint;
using Clock = SteadyClock;

// ---------------------------------------------------------------------------
// The path as polynomials: |r(w)|^2, t(w; move) and every c_i(w; move).

struct PathPolynomials {
  Polynomial norm_squared;
  std::array<AffinePolynomial, 3> t;
  std::vector<std::array<AffinePolynomial, 3>> c;  // per feature
};

Polynomial NormSquared(const std::array<Polynomial, 4>& r) {
  return r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
}

// How the decision variables enter the translation: t(w; move) =
// t_line(w) + t_scale sum_{i,k} xi_{3(i-1)+k} (w^i - w^tau) e_k, the free
// coefficients of Chesi (25) measured from the straight line t_line = w t_end.
struct TranslationModel {
  int degree = 1;
  int variable_count = 0;  // 3 (tau - 1), or 0 when the translation is held at zero
  double scale = 1.0;      // t_scale, units of t
};

std::array<AffinePolynomial, 3> AffineTranslation(const Eigen::Vector3d& t_end, const TranslationModel& model) {
  std::array<AffinePolynomial, 3> t;
  for (int k = 0; k < 3; ++k) {
    t[k] = Fixed(Polynomial({0.0, t_end(k)}));
    t[k].gradient.assign(model.variable_count, Polynomial());
  }
  for (int j = 0; j < model.variable_count; ++j) {
    std::vector<double> weight(model.degree + 1, 0.0);  // w^i - w^tau
    weight[j / 3 + 1] = model.scale;
    weight[model.degree] = -model.scale;
    t[j % 3].gradient[j] = Polynomial(weight);
  }
  return t;
}

// c_i = E(r)^T (h_i - t) = sum_k E^T e_k (h_ik - t_k) (Chesi (29) without K),
// with the rotation fixed to the straight line (gamma = 1).
PathPolynomials AffinePathModel(const PlanningScene& scene, const TranslationModel& model) {
  const CameraPath rotation(scene.R_initial_desired, Eigen::Vector3d::Zero(), 1, 1);
  std::array<std::array<Polynomial, 3>, 3> E_transpose_columns;
  for (int k = 0; k < 3; ++k) E_transpose_columns[k] = rotation.ScaledPointPolynomials(Eigen::Vector3d::Unit(k));
  PathPolynomials path{
      NormSquared(rotation.EulerParameterPolynomials()), AffineTranslation(scene.t_initial_desired, model), {}};
  for (const Eigen::Vector3d& h : scene.points_initial) {
    std::array<AffinePolynomial, 3> c;
    for (int k = 0; k < 3; ++k) {
      const AffinePolynomial offset = Fixed(Polynomial::Constant(h(k))) - path.t[k];
      for (int axis = 0; axis < 3; ++axis) c[axis] = c[axis] + E_transpose_columns[k][axis] * offset;
    }
    path.c.push_back(c);
  }
  return path;
}

// The same polynomials from a CameraPath (no decision variables): an
// independent construction for the residual of the returned certificate.
PathPolynomials PolynomialsOfPath(const CameraPath& path, const PlanningScene& scene) {
  PathPolynomials p;
  p.norm_squared = NormSquared(path.EulerParameterPolynomials());
  const std::array<Polynomial, 3> t = path.TranslationPolynomials();
  for (int k = 0; k < 3; ++k) p.t[k] = Fixed(t[k]);
  for (const Eigen::Vector3d& h : scene.points_initial) {
    const std::array<Polynomial, 3> c = path.ScaledPointPolynomials(h);
    p.c.push_back({Fixed(c[0]), Fixed(c[1]), Fixed(c[2])});
  }
  return p;
}

// ---------------------------------------------------------------------------
// One constraint polynomial per atom (see sos_planner.h), divided by its scale.

// The image constraint of Chesi (30), (32) on the corrected trajectory (28):
// c_z times sign (pixel - bound) - required, a polynomial when c_z > 0.
AffinePolynomial ImageConstraint(const ConstraintAtom& atom, const PlanningScene& scene,
                                 const std::array<AffinePolynomial, 3>& c) {
  const CameraIntrinsics& k = scene.camera.intrinsics();
  const bool horizontal = atom.side == ImageSide::kLeft || atom.side == ImageSide::kRight;
  const bool lower = atom.side == ImageSide::kLeft || atom.side == ImageSide::kTop;
  const double sign = lower ? 1.0 : -1.0;
  const double bound = lower ? 0.0 : (horizontal ? k.width - 1.0 : k.height - 1.0);
  const int axis = horizontal ? 0 : 1;
  const double a = scene.pixel_correction_initial[atom.index](axis);
  const double b = scene.pixel_correction_desired[atom.index](axis);
  // (pixel - bound) c_z = N + (principal + (1 - w) a + w b - bound) c_z.
  const AffinePolynomial N = horizontal ? k.fx * c[0] + k.skew * c[1] : k.fy * c[1];
  const double principal = horizontal ? k.cx : k.cy;
  const Polynomial offset({principal + a - bound, b - a});
  return sign * (N + offset * c[2]) - atom.required * c[2];
}

// The obstacle bound at t_ref: 2 (t_ref - o)^T (t - o) - |t_ref - o|^2 - d^2.
AffinePolynomial ObstacleConstraint(const ConstraintAtom& atom, const std::array<AffinePolynomial, 3>& t,
                                    const std::array<Polynomial, 3>& t_reference) {
  AffinePolynomial h = Fixed(Polynomial::Constant(-atom.required * atom.required));
  for (int k = 0; k < 3; ++k) {
    const Polynomial reference_offset = t_reference[k] - Polynomial::Constant(atom.vector_initial(k));
    h = h + (2.0 * reference_offset) * (t[k] - Fixed(Polynomial::Constant(atom.vector_initial(k))));
    h = h - Fixed(reference_offset * reference_offset);
  }
  return h;
}

// The unscaled constraint polynomial and its unscaled weight.
std::pair<AffinePolynomial, Polynomial> RawConstraint(const ConstraintAtom& atom, const PlanningScene& scene,
                                                      const PathPolynomials& path,
                                                      const std::array<Polynomial, 3>& t_reference,
                                                      const std::vector<double>& feature_depth) {
  switch (atom.kind) {
    case ConstraintKind::kImage:
      return {ImageConstraint(atom, scene, path.c[atom.index]),
              atom.reference * feature_depth[atom.index] * path.norm_squared};
    case ConstraintKind::kDepth:
      return {path.c[atom.index][2] - Fixed(atom.required * path.norm_squared), atom.reference * path.norm_squared};
    case ConstraintKind::kWorkspace: {
      AffinePolynomial h = Fixed(Polynomial::Constant(-atom.offset_m));
      for (int k = 0; k < 3; ++k) h = h + atom.vector_initial(k) * path.t[k];
      return {h, Polynomial::Constant(atom.reference)};
    }
    case ConstraintKind::kObstacle:
      return {ObstacleConstraint(atom, path.t, t_reference),
              Polynomial::Constant(2.0 * atom.required * atom.reference)};
    case ConstraintKind::kDeadZone:
      break;  // refused by PlanSos
  }
  VSPLAN_CHECK(false);
  return {};
}

// Each identity is divided by the largest coefficient of its weight, so that
// the normalized weight and the Gram entries are O(1); the ratio h / n, which
// m bounds, does not change.
std::vector<SosConstraint> BuildSosConstraints(const std::vector<ConstraintAtom>& atoms, const PlanningScene& scene,
                                               const PathPolynomials& path,
                                               const std::array<Polynomial, 3>& t_reference,
                                               const std::vector<double>& feature_depth) {
  std::vector<SosConstraint> constraints;
  for (const ConstraintAtom& atom : atoms) {
    auto [h, weight] = RawConstraint(atom, scene, path, t_reference, feature_depth);
    const double inverse_scale = 1.0 / weight.MaxAbsCoefficient();
    constraints.push_back({inverse_scale * h, inverse_scale * weight});
  }
  return constraints;
}

// D_i: the smaller depth of feature i at the two ends (units of t), kept
// away from zero so that a broken estimate cannot divide by it.
std::vector<double> FeatureReferenceDepths(const PlanningScene& scene) {
  std::vector<double> depths;
  for (const Eigen::Vector3d& h : scene.points_initial) {
    const double desired = (scene.R_initial_desired.transpose() * (h - scene.t_initial_desired)).z();
    depths.push_back(std::max(std::min(h.z(), desired), 1e-6 * scene.depth_scale));
  }
  return depths;
}

// ---------------------------------------------------------------------------
// The margin program on an active set (see sos_planner.h).

struct Accounting {
  SolverReport solver{"csdp", "", 0, 0};
  void Add(int return_code, int iterations) {
    solver.iterations += iterations;
    solver.solves += 1;
    solver.status = sos_internal::CsdpReturnCodeName(return_code) + " (" + std::to_string(return_code) + ")";
  }
};

bool IsSolved(int return_code) {
  return return_code == sos_internal::kCsdpSolved || return_code == sos_internal::kCsdpSolvedReducedAccuracy;
}

std::vector<double> ExactMargins(const std::vector<SosConstraint>& constraints, const Eigen::VectorXd& move) {
  std::vector<double> margins;
  for (const SosConstraint& c : constraints) margins.push_back(sos_internal::ExactMargin(c, move));
  return margins;
}

// The constraints within kSosActiveSetBand of the smallest exact margin at move,
// joined to `previous`.
std::vector<int> InitialActiveSet(const std::vector<SosConstraint>& constraints, const Eigen::VectorXd& move,
                                  std::vector<int> previous) {
  const std::vector<double> margins = ExactMargins(constraints, move);
  const double smallest = margins.empty() ? 0.0 : *std::min_element(margins.begin(), margins.end());
  for (size_t c = 0; c < margins.size(); ++c) {
    if (margins[c] <= smallest + kSosActiveSetBand) previous.push_back(static_cast<int>(c));
  }
  std::sort(previous.begin(), previous.end());
  previous.erase(std::unique(previous.begin(), previous.end()), previous.end());
  return previous;
}

struct RoundSolution {
  int return_code = sos_internal::kCsdpSolved;
  Eigen::VectorXd move;
  double margin = 0.0;          // the exact margin of the path over every constraint
  double program_margin = 0.0;  // CSDP's optimum on the active set
  std::vector<int> active;
};

// Constraint generation: the program on the active set is a relaxation of the
// full one (its margin is an upper bound); once its solution satisfies every
// other constraint with that margin (exact minima, kSosActiveSetTolerance),
// it solves the full program. Otherwise the violated constraints join and the
// program is solved again; at most every constraint joins.
RoundSolution SolveOnActiveSet(const std::vector<SosConstraint>& constraints, std::vector<int> active,
                               int decision_count, Clock::time_point deadline, Accounting* accounting) {
  for (size_t iteration = 0; iteration <= constraints.size(); ++iteration) {
    const sos_internal::MarginSolution solution = sos_internal::SolveMarginProgram(
        constraints, active, decision_count, {kSosTranslationBound, kSosMarginCap, kSosDeviationWeight}, deadline);
    accounting->Add(solution.return_code, solution.iterations);
    if (!IsSolved(solution.return_code)) return {solution.return_code, {}, 0.0, 0.0, active};
    const std::vector<double> margins = ExactMargins(constraints, solution.move);
    std::vector<bool> is_active(constraints.size(), false);
    for (int c : active) is_active[c] = true;
    std::vector<int> violated;
    for (size_t c = 0; c < margins.size(); ++c) {
      if (!is_active[c] && margins[c] < solution.margin - kSosActiveSetTolerance)
        violated.push_back(static_cast<int>(c));
    }
    // The most violated first: the optimum binds few constraints (generically
    // at most decision_count + 1), so a small active set usually suffices.
    const size_t join = std::min<size_t>(violated.size(), kSosActiveSetJoin);
    std::partial_sort(violated.begin(), violated.begin() + join, violated.end(),
                      [&](int a, int b) { return margins[a] < margins[b]; });
    std::vector<int> joined = active;
    joined.insert(joined.end(), violated.begin(), violated.begin() + join);
    if (joined.size() == active.size()) {
      const double path_margin = margins.empty() ? solution.margin : *std::min_element(margins.begin(), margins.end());
      return {solution.return_code, solution.move, path_margin, solution.margin, active};
    }
    std::sort(joined.begin(), joined.end());
    active = std::move(joined);
  }
  VSPLAN_CHECK(false);  // unreachable: the last iteration has every constraint active
  return {};
}

// ---------------------------------------------------------------------------
// The planner.

struct Context {
  const PlanningScene& scene;
  const std::vector<ConstraintAtom>& atoms;
  TranslationModel translation;
  Eigen::VectorXd x_line;  // the straight line's free coefficients
  PathPolynomials model;
  std::vector<double> feature_depth;
  Clock::time_point deadline;
};

CameraPath PathOf(const Context& context, const Eigen::VectorXd& move) {
  // A translation held at zero has no variables: x is the (zero) line itself.
  const Eigen::VectorXd x =
      move.size() == 0 ? context.x_line : Eigen::VectorXd(context.x_line + context.translation.scale * move);
  return CameraPath::FromFreeCoefficients(context.scene.R_initial_desired, context.scene.t_initial_desired, 1,
                                          context.translation.degree, x);
}

struct Best {
  RoundSolution round;
  std::array<Polynomial, 3> t_reference;  // the linearization point of its program
};

struct SearchOutcome {
  std::optional<Best> best;
  bool timed_out = false;
  bool failed = false;
  int rounds = 0;
};

bool HasObstacles(const std::vector<ConstraintAtom>& atoms) {
  return std::any_of(atoms.begin(), atoms.end(),
                     [](const ConstraintAtom& a) { return a.kind == ConstraintKind::kObstacle; });
}

std::array<Polynomial, 3> StraightLine(const Eigen::Vector3d& t_end) {
  return {Polynomial({0.0, t_end(0)}), Polynomial({0.0, t_end(1)}), Polynomial({0.0, t_end(2)})};
}

// Sequential convex programming over the obstacle bound (sos_planner.h): each
// round linearizes at the previous round's path; the margin cannot decrease.
SearchOutcome Search(const Context& context, PlannerObjective objective, Accounting* accounting) {
  SearchOutcome outcome;
  std::array<Polynomial, 3> t_reference = StraightLine(context.scene.t_initial_desired);
  Eigen::VectorXd move = Eigen::VectorXd::Zero(context.translation.variable_count);
  std::vector<int> active;
  // Without obstacles, or with nothing to decide, one round is the answer.
  const bool linearized = HasObstacles(context.atoms) && context.translation.variable_count > 0;
  const int rounds = linearized ? kSosMaxRounds : 1;
  for (int r = 0; r < rounds; ++r) {
    if (Clock::now() > context.deadline) {
      outcome.timed_out = true;
      break;
    }
    const std::vector<SosConstraint> constraints =
        BuildSosConstraints(context.atoms, context.scene, context.model, t_reference, context.feature_depth);
    const RoundSolution round = SolveOnActiveSet(constraints, InitialActiveSet(constraints, move, active),
                                                 context.translation.variable_count, context.deadline, accounting);
    outcome.timed_out = round.return_code == sos_internal::kCsdpStoppedByUser;
    outcome.failed = !outcome.timed_out && !IsSolved(round.return_code);
    if (outcome.timed_out || outcome.failed) break;
    outcome.rounds = r + 1;
    const bool improved = !outcome.best || round.margin > outcome.best->round.margin + kSosRoundTolerance;
    if (!outcome.best || round.margin > outcome.best->round.margin) outcome.best = Best{round, t_reference};
    if (!improved) break;
    if (objective == PlannerObjective::kFeasible &&
        CertifyPath(PathOf(context, round.move), context.scene, context.atoms).certified)
      break;
    move = round.move;
    active = round.active;
    t_reference = PathOf(context, move).TranslationPolynomials();
  }
  return outcome;
}

// ---------------------------------------------------------------------------
// The certificate of the returned path.

double MinEigenvalue(const Eigen::MatrixXd& G) {
  if (G.size() == 0) return std::numeric_limits<double>::infinity();
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(G, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

// Gram matrices of h - m n for every atom, with the constraint polynomials
// rebuilt from the CameraPath itself (independently of the affine model the
// program used) and m = the path's exact margin minus kSosCertificateBackoff.
// Returns false when the deadline stopped a program.
bool CertifyWithGramMatrices(const Context& context, const CameraPath& path, const Best& best, Accounting* accounting,
                             SosCertificate* certificate) {
  const std::vector<SosConstraint> rebuilt = BuildSosConstraints(
      context.atoms, context.scene, PolynomialsOfPath(path, context.scene), best.t_reference, context.feature_depth);
  *certificate = SosCertificate{};
  certificate->margin = best.round.margin - kSosCertificateBackoff;
  certificate->program_margin = best.round.program_margin;
  certificate->active_constraints = static_cast<int>(best.round.active.size());
  certificate->min_gram_eigenvalue = rebuilt.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < rebuilt.size(); ++c) {
    SosConstraintCertificate entry;
    entry.atom = static_cast<int>(c);
    entry.constraint = rebuilt[c].h.constant;
    entry.weight = rebuilt[c].weight;
    entry.degree = std::max(entry.constraint.Degree(), entry.weight.Degree());
    const Polynomial p = entry.constraint - certificate->margin * entry.weight;
    const sos_internal::GramSolution gram = sos_internal::SolveGramProgram(p, entry.degree, 1.0, context.deadline);
    accounting->solver.iterations += gram.iterations;
    accounting->solver.solves += 1;
    if (gram.return_code == sos_internal::kCsdpStoppedByUser) return false;
    entry.gram_0 = gram.gram_0;
    entry.gram_1 = gram.gram_1;
    entry.min_eigenvalue = std::min(MinEigenvalue(entry.gram_0), MinEigenvalue(entry.gram_1));
    entry.residual = (LukacsPolynomial(entry.degree, entry.gram_0, entry.gram_1) - p).MaxAbsCoefficient();
    certificate->min_gram_eigenvalue = std::min(certificate->min_gram_eigenvalue, entry.min_eigenvalue);
    certificate->max_residual = std::max(certificate->max_residual, entry.residual);
    certificate->constraints.push_back(std::move(entry));
  }
  return true;
}

}  // namespace

std::optional<Error> SosApplicability(const PlanningScene& scene) {
  const CameraIntrinsics& k = scene.camera.intrinsics();
  if (k.xi != 0.0)
    return Error{ErrorCode::kMethodUnsupported,
                 "sos plans for a pinhole camera only (xi = 0): with xi = " + std::to_string(k.xi) +
                     " the image constraints are not polynomial in the translation",
                 "/planner/method"};
  if (k.dead_zone_radius_px > 0.0)
    return Error{ErrorCode::kMethodUnsupported, "sos does not plan with a dead zone (dead_zone_radius_px > 0)",
                 "/planner/method"};
  return std::nullopt;
}

namespace {

Context MakeContext(const PlanningScene& scene, const std::vector<ConstraintAtom>& atoms, const PlannerOptions& options,
                    Clock::time_point start) {
  TranslationModel translation;
  translation.degree = options.translation_degree;
  translation.variable_count = scene.bearing_only ? 0 : 3 * (options.translation_degree - 1);
  translation.scale = std::max(scene.t_initial_desired.norm(), scene.depth_scale);
  Eigen::VectorXd x_line = Eigen::VectorXd::Zero(3 * (options.translation_degree - 1));
  if (options.translation_degree > 1) x_line.head<3>() = scene.t_initial_desired;
  const auto limit = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double, std::milli>(std::min(options.time_limit_ms, 1e12)));
  return Context{
      scene,        atoms, translation, x_line, AffinePathModel(scene, translation), FeatureReferenceDepths(scene),
      start + limit};
}

// A path found by a later round's cut-off still counts when the rounds before
// certified it; without a complete SOS certificate the plan is not certified.
PlanStatus StatusOf(const SearchOutcome& outcome, bool certificate_complete, bool certified) {
  if (!outcome.best) return outcome.failed ? PlanStatus::kSolverFailed : PlanStatus::kTimeLimit;
  if (!certificate_complete) return PlanStatus::kTimeLimit;
  if (certified) return PlanStatus::kCertified;
  return outcome.timed_out ? PlanStatus::kTimeLimit : PlanStatus::kInfeasible;
}

}  // namespace

Result<Plan> PlanSos(const PlanningScene& scene, const PlanConstraints& constraints, const PlannerOptions& options,
                     SosCertificate* certificate) {
  const Clock::time_point start = Clock::now();
  VSPLAN_CHECK(scene.pixel_correction_initial.size() == scene.points_initial.size() &&
               scene.pixel_correction_desired.size() == scene.points_initial.size());
  const std::vector<ConstraintAtom> atoms = BuildConstraintAtoms(scene, constraints);
  const Context context = MakeContext(scene, atoms, options, start);
  Accounting accounting;
  const SearchOutcome outcome = Search(context, options.objective, &accounting);
  Plan plan;
  plan.method = PlannerMethod::kSos;
  plan.path = PathOf(
      context, outcome.best ? outcome.best->round.move : Eigen::VectorXd::Zero(context.translation.variable_count));
  bool certificate_complete = false;
  if (outcome.best) {
    SosCertificate sos;
    certificate_complete = CertifyWithGramMatrices(context, *plan.path, *outcome.best, &accounting, &sos);
    sos.rounds = outcome.rounds;
    if (certificate_complete) {
      plan.sos_min_gram_eigenvalue = sos.min_gram_eigenvalue;
      plan.sos_max_residual = sos.max_residual;
      if (certificate) *certificate = std::move(sos);
    }
  }
  plan.solver = accounting.solver;
  plan.planning_ms = MillisecondsSince(start);
  const Clock::time_point certification_start = Clock::now();
  plan.certificate = CertifyPath(*plan.path, scene, atoms);
  plan.certification_ms = MillisecondsSince(certification_start);
  plan.status = StatusOf(outcome, certificate_complete, plan.certificate.certified);
  return plan;
}

}  // namespace vsplan
