#include "pbvs_planner.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "elapsed_time.h"
#include "qp_banded.h"
#include "vsplan/core/geometry/rotation.h"

namespace vsplan {

namespace {

using Clock = SteadyClock;
using internal::BandedQp;
using internal::BandedQpSolution;
using internal::BandedQpStatus;

// Coplanarity of the target (TargetPlaneHalfSpace): RMS distance to the
// best-fit plane over the RMS spread of the points.
constexpr double kCoplanarTolerance = 1e-3;
// The speed box is checked on the result with this relative tolerance (the
// interior-point iterates stay strictly inside; this absorbs rounding).
constexpr double kSpeedTolerance = 1e-9;
// The jerk term couples t_k .. t_{k+3}: three blocks of three coordinates.
constexpr int kHessianBandwidth = 11;
// When the QP cannot hold every row, breaking a speed bound costs this many
// times more than breaking a geometric row: the least-violation plan stays
// executable by the robot whenever that is possible.
constexpr double kSpeedPenaltyWeight = 10.0;
// Two exchange points of an atom closer than this fraction of Ts are one.
constexpr double kSameInstant = 1e-9;

// ---------------------------------------------------------------------------
// Step 1: the rotation about the fixed axis (Wang §IV-A, (17), (19)).

struct RotationProfile {
  Eigen::Matrix3d R_initial_start = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_initial_goal = Eigen::Matrix3d::Identity();
  Eigen::Vector3d axis_camera = Eigen::Vector3d::UnitZ();  // unit; the same in every camera frame along the path
  std::vector<double> angle_rad;                           // per sample, N + 1
  bool complete = true;                                    // angle_rad[N] is the whole rotation

  int steps() const { return static_cast<int>(angle_rad.size()) - 1; }
  double RateRadps(int step, double Ts) const { return (angle_rad[step + 1] - angle_rad[step]) / Ts; }
  Eigen::Vector3d AngularVelocityCamera(int step, double Ts) const { return RateRadps(step, Ts) * axis_camera; }
  // The goal exactly at the end of a complete rotation (the held-twist pose
  // there agrees to rounding).
  Eigen::Matrix3d R_initial_camera(int sample) const {
    if (complete && sample == steps()) return R_initial_goal;
    return R_initial_start * ExpSO3(angle_rad[sample] * axis_camera);
  }
};

// Angles of the rotation at constant rate k (rad/s) from 0 to theta, held at
// theta once reached: the discrete form of (19).
RotationProfile ProfileAtRate(const Eigen::Matrix3d& R_start, const Eigen::Matrix3d& R_goal,
                              const Eigen::Vector3d& axis, double theta, double rate_radps, int steps, double Ts) {
  RotationProfile profile{R_start, R_goal, axis, {}, true};
  for (int k = 0; k <= steps; ++k) profile.angle_rad.push_back(std::min(theta, rate_radps * Ts * k));
  profile.complete = profile.angle_rad.back() >= theta * (1.0 - 1e-12);
  if (profile.complete) profile.angle_rad.back() = theta;
  return profile;
}

// The rotation profiles to try, in the order of Algorithm 1 step 4 (header).
std::vector<RotationProfile> CandidateProfiles(const Eigen::Matrix3d& R_start, const Eigen::Matrix3d& R_goal,
                                               const PlanConstraints& constraints, int steps, double Ts) {
  const Eigen::Vector3d rotation_vector = LogSO3(R_start.transpose() * R_goal);
  const double theta = rotation_vector.norm();
  const Eigen::Vector3d axis = theta > 0.0 ? Eigen::Vector3d(rotation_vector / theta) : Eigen::Vector3d::UnitZ();
  const double uniform_radps = theta / (steps * Ts);
  if (!constraints.max_angular_speed_radps || theta == 0.0)
    return {ProfileAtRate(R_start, R_goal, axis, theta, uniform_radps, steps, Ts)};
  // Wang (5) per camera axis: |k u_i| <= beta.
  const double max_radps = *constraints.max_angular_speed_radps / axis.cwiseAbs().maxCoeff();
  if (uniform_radps > max_radps) return {ProfileAtRate(R_start, R_goal, axis, theta, max_radps, steps, Ts)};
  std::vector<RotationProfile> profiles{ProfileAtRate(R_start, R_goal, axis, theta, uniform_radps, steps, Ts)};
  if (max_radps > uniform_radps * (1.0 + 1e-6))
    profiles.push_back(ProfileAtRate(R_start, R_goal, axis, theta, max_radps, steps, Ts));
  return profiles;
}

// ---------------------------------------------------------------------------
// Step 2: the translation QP in the positions t_1 .. t_{N-1} (header).

struct Problem {
  const PlanningScene& scene;
  const PlanConstraints& constraints;
  const std::vector<ConstraintAtom>& atoms;
  RotationProfile rotation;
  Eigen::Vector3d t_start;
  Eigen::Vector3d t_goal;
  int steps;
  double Ts;
  std::vector<Eigen::Matrix3d> R;          // R_initial_camera per sample (N + 1)
  std::vector<Eigen::Matrix3d> B;          // Wang (23), per step
  std::vector<Eigen::Matrix3d> B_inverse;  // v_k = B_k^-1 (t_{k+1} - t_k)

  bool IsFree(int sample) const { return sample > 0 && sample < steps; }
  int Column(int sample) const { return 3 * (sample - 1); }
  const Eigen::Vector3d& Fixed(int sample) const { return sample == 0 ? t_start : t_goal; }
  int VariableCount() const { return 3 * (steps - 1); }
};

Problem MakeProblem(const PlanningScene& scene, const PlanConstraints& constraints,
                    const std::vector<ConstraintAtom>& atoms, RotationProfile rotation, const Eigen::Vector3d& t_start,
                    int steps, double Ts) {
  Problem p{scene, constraints, atoms, std::move(rotation), t_start, scene.t_initial_desired, steps, Ts, {}, {}, {}};
  for (int k = 0; k <= steps; ++k) p.R.push_back(p.rotation.R_initial_camera(k));
  for (int k = 0; k < steps; ++k) {
    p.B.push_back(TranslationInputMatrix(p.R[k], p.rotation.AngularVelocityCamera(k, Ts), Ts));
    p.B_inverse.push_back(p.B.back().inverse());
  }
  return p;
}

// One term of a linear expression in the positions: C t_sample.
struct Term {
  int sample;
  Eigen::Matrix3d C;
};

// Adds the residual sum_i C_i t_i (three rows, one per coordinate) to the
// objective 1/2 |J x - d|^2; fixed samples go to d.
void AddSquaredResidual(const Problem& p, const std::vector<Term>& terms, BandedQp* qp) {
  Eigen::Vector3d constant = Eigen::Vector3d::Zero();
  for (const Term& term : terms)
    if (!p.IsFree(term.sample)) constant += term.C * p.Fixed(term.sample);
  for (int i = 0; i < 3; ++i) {
    bool any = false;
    for (const Term& term : terms) {
      if (!p.IsFree(term.sample)) continue;
      for (int j = 0; j < 3; ++j) {
        if (term.C(i, j) == 0.0) continue;
        qp->residuals.AddEntry(p.Column(term.sample) + j, term.C(i, j));
        any = true;
      }
    }
    if (any) qp->residuals.FinishRow(-constant(i));
  }
}

// Wang (25a): |v|^2 plus the squared discrete velocity, acceleration and jerk
// (the objective is 1/2 of it; the factor changes nothing).
void AddCost(const Problem& p, BandedQp* qp) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const double Ts = p.Ts;
  for (int k = 0; k < p.steps; ++k) {
    AddSquaredResidual(p, {{k + 1, p.B_inverse[k]}, {k, -p.B_inverse[k]}}, qp);
    AddSquaredResidual(p, {{k + 1, I / Ts}, {k, -I / Ts}}, qp);
  }
  const double Ts2 = Ts * Ts, Ts3 = Ts2 * Ts;
  for (int k = 0; k + 2 <= p.steps; ++k)
    AddSquaredResidual(p, {{k + 2, I / Ts2}, {k + 1, -2.0 * I / Ts2}, {k, I / Ts2}}, qp);
  for (int k = 0; k + 3 <= p.steps; ++k)
    AddSquaredResidual(p, {{k + 3, I / Ts3}, {k + 2, -3.0 * I / Ts3}, {k + 1, 3.0 * I / Ts3}, {k, -I / Ts3}}, qp);
}

// One row sum_i q_i^T t_i <= rhs; skipped when every sample is fixed.
void AddRow(const Problem& p, const std::vector<std::pair<int, Eigen::RowVector3d>>& terms, double rhs, BandedQp* qp,
            double penalty_weight = 1.0) {
  bool any_free = false;
  for (const auto& [sample, q] : terms) {
    if (p.IsFree(sample)) {
      any_free = any_free || q.squaredNorm() > 0.0;
    } else {
      rhs -= q.dot(p.Fixed(sample));
    }
  }
  if (!any_free) return;
  for (const auto& [sample, q] : terms)
    if (p.IsFree(sample))
      for (int i = 0; i < 3; ++i)
        if (q(i) != 0.0) qp->constraints.AddEntry(p.Column(sample) + i, q(i));
  qp->constraints.FinishRow(rhs, penalty_weight);
}

// Speed box (6) on the camera-frame velocity of every step.
void AddSpeedRows(const Problem& p, double max_speed_mps, BandedQp* qp) {
  for (int k = 0; k < p.steps; ++k)
    for (int i = 0; i < 3; ++i)
      for (double sign : {1.0, -1.0}) {
        const Eigen::RowVector3d row = sign * p.B_inverse[k].row(i);
        AddRow(p, {{k + 1, row}, {k, -row}}, max_speed_mps, qp, kSpeedPenaltyWeight);
      }
}

// A constraint instant: atom `atom` at time step Ts + tau (tau = 0: sample).
struct ConstraintPoint {
  int atom;
  int step;
  double tau_s;
};

// The pose at a constraint instant: t = (I - A1) t_k + A1 t_{k+1}.
struct InstantGeometry {
  Eigen::Matrix3d R_initial_camera;
  Eigen::Matrix3d A1;
  double w;
};

InstantGeometry GeometryAt(const Problem& p, int step, double tau_s) {
  InstantGeometry g;
  const Eigen::Vector3d omega = p.rotation.AngularVelocityCamera(std::min(step, p.steps - 1), p.Ts);
  g.R_initial_camera = tau_s == 0.0 ? p.R[step] : Eigen::Matrix3d(p.R[step] * ExpSO3(omega * tau_s));
  g.A1 = tau_s == 0.0 ? Eigen::Matrix3d::Zero()
                      : Eigen::Matrix3d(TranslationInputMatrix(p.R[step], omega, tau_s) * p.B_inverse[step]);
  g.w = (step * p.Ts + tau_s) / (p.steps * p.Ts);
  return g;
}

// The camera-frame row r of a pinhole image side, r^T c >= 0 (header),
// tightened by `tightening_px`, at w (Chesi (28) correction).
Eigen::RowVector3d ImageSideRow(const PlanningScene& scene, const ConstraintAtom& atom, double w,
                                double tightening_px) {
  const CameraIntrinsics& k = scene.camera.intrinsics();
  const Eigen::Vector2d correction =
      (1.0 - w) * scene.pixel_correction_initial[atom.index] + w * scene.pixel_correction_desired[atom.index];
  const double m = atom.required + tightening_px;
  switch (atom.side) {
    case ImageSide::kLeft:
      return {k.fx, k.skew, k.cx + correction.x() - m};
    case ImageSide::kRight:
      return {-k.fx, -k.skew, k.width - 1.0 - m - k.cx - correction.x()};
    case ImageSide::kTop:
      return {0.0, k.fy, k.cy + correction.y() - m};
    case ImageSide::kBottom:
      return {0.0, -k.fy, k.height - 1.0 - m - k.cy - correction.y()};
  }
  return {0.0, 0.0, 0.0};
}

// The half-space q^T t <= beta that enforces the atom at the instant;
// nullopt for atoms the QP does not carry (dead zone).
std::optional<std::pair<Eigen::RowVector3d, double>> AtomHalfSpace(const Problem& p, const ConstraintAtom& atom,
                                                                   const InstantGeometry& g,
                                                                   const Eigen::Vector3d& t_reference) {
  const double tightening = kPbvsRelativeTightening * atom.reference;
  switch (atom.kind) {
    case ConstraintKind::kImage: {
      const Eigen::RowVector3d q =
          ImageSideRow(p.scene, atom, g.w, kPbvsImageTighteningPx) * g.R_initial_camera.transpose();
      return std::pair{q, q.dot(p.scene.points_initial[atom.index])};
    }
    case ConstraintKind::kDepth: {
      const Eigen::RowVector3d q = g.R_initial_camera.col(2).transpose();
      return std::pair{q, q.dot(p.scene.points_initial[atom.index]) - atom.required - tightening};
    }
    case ConstraintKind::kWorkspace:
      return std::pair{Eigen::RowVector3d(-atom.vector_initial.transpose()), -atom.offset_m - tightening};
    case ConstraintKind::kObstacle: {
      // The tangent half-space at the point of the sphere nearest the reference.
      Eigen::Vector3d n = t_reference - atom.vector_initial;
      if (n.norm() == 0.0) n = p.t_goal - p.t_start;
      if (n.norm() == 0.0) n = Eigen::Vector3d::UnitX();
      n.normalize();
      return std::pair{Eigen::RowVector3d(-n.transpose()), -n.dot(atom.vector_initial) - atom.required - tightening};
    }
    case ConstraintKind::kDeadZone:
      return std::nullopt;
  }
  return std::nullopt;
}

void AddConstraintRow(const Problem& p, const ConstraintPoint& point, const Eigen::Vector3d& t_reference,
                      BandedQp* qp) {
  const InstantGeometry g = GeometryAt(p, point.step, point.tau_s);
  const auto half_space = AtomHalfSpace(p, p.atoms[point.atom], g, t_reference);
  if (!half_space) return;
  const Eigen::RowVector3d& q = half_space->first;
  if (point.tau_s == 0.0) {
    AddRow(p, {{point.step, q}}, half_space->second, qp);
    return;
  }
  const Eigen::RowVector3d q1 = q * g.A1;
  AddRow(p, {{point.step, q - q1}, {point.step + 1, q1}}, half_space->second, qp);
}

// The straight line between start and goal, or the last motion: where the
// obstacles are linearized.
Eigen::Vector3d ReferencePosition(const Problem& p, const std::optional<SampledMotion>& previous,
                                  const ConstraintPoint& point) {
  if (previous) return PoseInStep(*previous, point.step, point.tau_s).t_initial_camera;
  const double w = (point.step * p.Ts + point.tau_s) / (p.steps * p.Ts);
  return p.t_start + w * (p.t_goal - p.t_start);
}

void Reserve(size_t rows, size_t entries, internal::SparseRows* sparse) {
  sparse->row_start.reserve(rows + 1);
  sparse->rhs.reserve(rows);
  sparse->penalty_weight.reserve(rows);
  sparse->columns.reserve(entries);
  sparse->values.reserve(entries);
}

BandedQp BuildQp(const Problem& p, const std::vector<ConstraintPoint>& points,
                 const std::optional<SampledMotion>& previous) {
  BandedQp qp;
  qp.variables = p.VariableCount();
  qp.bandwidth = kHessianBandwidth;
  Reserve(12 * p.steps, 4 * 12 * p.steps, &qp.residuals);
  Reserve(points.size() + 6 * p.steps, 6 * (points.size() + 6 * p.steps), &qp.constraints);
  AddCost(p, &qp);
  if (p.constraints.max_linear_speed_mps) AddSpeedRows(p, *p.constraints.max_linear_speed_mps, &qp);
  for (const ConstraintPoint& point : points) AddConstraintRow(p, point, ReferencePosition(p, previous, point), &qp);
  return qp;
}

// Every QP-carried atom at every free sample (Wang's constraints at each k).
std::vector<ConstraintPoint> SamplePoints(const Problem& p) {
  std::vector<ConstraintPoint> points;
  for (int k = 1; k < p.steps; ++k)
    for (int a = 0; a < static_cast<int>(p.atoms.size()); ++a)
      if (p.atoms[a].kind != ConstraintKind::kDeadZone) points.push_back({a, k, 0.0});
  return points;
}

std::vector<Eigen::Vector3d> PositionsOf(const Problem& p, const Eigen::VectorXd& x) {
  std::vector<Eigen::Vector3d> t{p.t_start};
  for (int k = 1; k < p.steps; ++k) t.push_back(x.segment<3>(p.Column(k)));
  t.push_back(p.t_goal);
  return t;
}

Eigen::VectorXd StraightLine(const Problem& p) {
  Eigen::VectorXd x(p.VariableCount());
  for (int k = 1; k < p.steps; ++k)
    x.segment<3>(p.Column(k)) = p.t_start + (static_cast<double>(k) / p.steps) * (p.t_goal - p.t_start);
  return x;
}

SampledMotion MotionOf(const Problem& p, const Eigen::VectorXd& x) {
  SampledMotion motion;
  motion.sample_period_s = p.Ts;
  motion.t_initial_camera = PositionsOf(p, x);
  motion.R_initial_camera = p.R;
  for (int k = 0; k < p.steps; ++k) {
    const Eigen::Vector3d v_camera = p.B_inverse[k] * (motion.t_initial_camera[k + 1] - motion.t_initial_camera[k]);
    motion.linear_velocity_initial_mps.push_back(motion.R_initial_camera[k] * v_camera);
    motion.angular_velocity_camera_radps.push_back(p.rotation.AngularVelocityCamera(k, p.Ts));
  }
  return motion;
}

bool SpeedsHold(const Problem& p, const SampledMotion& motion) {
  if (!p.constraints.max_linear_speed_mps) return true;
  const double bound = *p.constraints.max_linear_speed_mps * (1.0 + kSpeedTolerance);
  for (int k = 0; k < p.steps; ++k)
    if (LinearVelocityCamera(motion, k).cwiseAbs().maxCoeff() > bound) return false;
  return true;
}

// The violated atoms' argmin instants that the QP does not yet constrain.
bool AddExchangePoints(const Problem& p, const PathCertificate& certificate, std::vector<ConstraintPoint>* points) {
  bool added = false;
  for (int a = 0; a < static_cast<int>(certificate.minima.size()); ++a) {
    const ConstraintMinimum& m = certificate.minima[a];
    if (m.satisfied() || m.atom.kind == ConstraintKind::kDeadZone) continue;
    const double time_s = m.w * p.steps * p.Ts;
    const int step = std::clamp(static_cast<int>(std::floor(time_s / p.Ts)), 0, p.steps - 1);
    const double tau_s = time_s - step * p.Ts;
    if (tau_s <= kSameInstant * p.Ts || tau_s >= (1.0 - kSameInstant) * p.Ts) continue;  // a sample: in the QP already
    const bool known = std::any_of(points->begin(), points->end(), [&](const ConstraintPoint& q) {
      return q.atom == a && q.step == step && std::abs(q.tau_s - tau_s) <= kSameInstant * p.Ts;
    });
    if (known) continue;
    points->push_back({a, step, tau_s});
    added = true;
  }
  return added;
}

// ---------------------------------------------------------------------------
// Algorithm 1 steps 2–4 for one rotation profile.

struct Attempt {
  SampledMotion motion;
  PathCertificate certificate;
  BandedQpStatus qp_status = BandedQpStatus::kOptimal;
  bool speeds_hold = true;
  bool rotation_complete = true;
};

struct Budget {
  Clock::time_point deadline;
  SolverReport* report;
  double* certification_ms;
};

BandedQpSolution SolveQp(const Problem& p, const BandedQp& qp, const Eigen::VectorXd& x_start, const Budget& budget) {
  if (p.VariableCount() == 0) {  // one step: nothing to choose
    BandedQpSolution fixed;
    fixed.status = BandedQpStatus::kOptimal;
    fixed.x = x_start;
    return fixed;
  }
  internal::BandedQpSettings settings;
  settings.deadline = budget.deadline;
  BandedQpSolution solution = internal::SolveBandedQp(qp, x_start, settings);
  budget.report->iterations += solution.iterations;
  budget.report->solves += solution.solves;
  return solution;
}

bool HasObstacles(const Problem& p) {
  return std::any_of(p.atoms.begin(), p.atoms.end(),
                     [](const ConstraintAtom& atom) { return atom.kind == ConstraintKind::kObstacle; });
}

// Algorithm 1 steps 3–4: the QP, its certificate, and rounds of exchange
// points (and obstacle re-linearization) until certified.
Attempt PlanWithProfile(const Problem& p, const Budget& budget) {
  std::vector<ConstraintPoint> points = SamplePoints(p);
  Eigen::VectorXd x = StraightLine(p);
  std::optional<SampledMotion> previous;
  Attempt attempt;
  attempt.rotation_complete = p.rotation.complete;
  for (int round = 0; round <= kPbvsMaxExchangeRounds; ++round) {
    const BandedQpSolution solution = SolveQp(p, BuildQp(p, points, previous), x, budget);
    attempt.qp_status = solution.status;
    if (solution.status == BandedQpStatus::kTimeLimit || !solution.x.allFinite()) return attempt;
    x = solution.x;
    attempt.motion = MotionOf(p, x);
    const Clock::time_point certification_start = Clock::now();
    attempt.certificate = CertifySampledMotion(attempt.motion, p.scene, p.atoms);
    *budget.certification_ms += MillisecondsSince(certification_start);
    attempt.speeds_hold = SpeedsHold(p, attempt.motion);
    previous = attempt.motion;
    if (attempt.certificate.certified || solution.status != BandedQpStatus::kOptimal) break;
    if (Clock::now() > budget.deadline) break;
    // The obstacles' tangent half-spaces move to the new path (sequential
    // convex restriction); otherwise more instants help only when the QP's
    // own rows hold.
    const bool relinearize = HasObstacles(p);
    if (!relinearize && solution.broken_rows > 0) break;
    if (!AddExchangePoints(p, attempt.certificate, &points) && !relinearize) break;
  }
  return attempt;
}

bool Succeeded(const Attempt& a) { return a.certificate.certified && a.speeds_hold && a.rotation_complete; }

PlanStatus StatusOf(const Attempt& a) {
  if (a.qp_status == BandedQpStatus::kTimeLimit) return PlanStatus::kTimeLimit;
  if (Succeeded(a)) return PlanStatus::kCertified;
  if (a.qp_status != BandedQpStatus::kOptimal) return PlanStatus::kSolverFailed;
  return PlanStatus::kInfeasible;
}

// The QP's word, or why a solved QP is not a plan: the rotation does not
// complete, or the speed bounds break where the geometry is certified.
std::string SolverStatusOf(const Attempt& a) {
  if (a.qp_status != BandedQpStatus::kOptimal) return std::string(internal::BandedQpStatusName(a.qp_status));
  if (!a.rotation_complete) return "rotation_incomplete";
  if (!a.speeds_hold && a.certificate.certified) return "speed_bound";
  return "optimal";
}

// ---------------------------------------------------------------------------
// Validation.

}  // namespace

std::optional<Error> PbvsApplicability(const PlanningScene& scene) {
  if (!scene.metric || scene.bearing_only)
    return Error{ErrorCode::kMethodUnsupported,
                 "pbvs needs a metric pose: give target_model or scale.distance_m (Wang's translation kinematics "
                 "and speed bounds are in metres)",
                 "/planner/method"};
  if (scene.camera.xi() != 0.0)
    return Error{ErrorCode::kMethodUnsupported,
                 "pbvs plans pinhole cameras only (xi = 0): the visibility cones of Wang (11)-(14) are linear in "
                 "the camera-frame point only for a perspective projection; use maxmin",
                 "/planner/method"};
  return std::nullopt;
}

namespace {

Plan PlanOf(const Attempt& attempt, const SolverReport& report) {
  Plan plan;
  plan.method = PlannerMethod::kPbvs;
  plan.status = StatusOf(attempt);
  plan.certificate = attempt.certificate;
  if (!attempt.motion.R_initial_camera.empty()) plan.motion = attempt.motion;
  plan.solver = report;
  plan.solver.status = SolverStatusOf(attempt);
  return plan;
}

}  // namespace

std::optional<WorkspaceHalfSpace> TargetPlaneHalfSpace(const PlanningScene& scene) {
  const int n = static_cast<int>(scene.points_initial.size());
  if (n < 3) return std::nullopt;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& h : scene.points_initial) centroid += h / n;
  Eigen::Matrix3Xd centered(3, n);
  for (int i = 0; i < n; ++i) centered.col(i) = scene.points_initial[i] - centroid;
  const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centered, Eigen::ComputeFullU);
  const double spread = centered.norm();
  if (!(spread > 0.0) || svd.singularValues()(2) > kCoplanarTolerance * spread) return std::nullopt;
  Eigen::Vector3d normal = svd.matrixU().col(2);
  if (normal.dot(-centroid) < 0.0) normal = -normal;  // toward the initial camera
  double offset_m = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& h : scene.points_initial) offset_m = std::max(offset_m, normal.dot(h));
  if (!(offset_m < 0.0)) return std::nullopt;  // the initial camera is not strictly in front of the plane
  return WorkspaceHalfSpace{normal, offset_m};
}

std::vector<ConstraintAtom> PbvsConstraintAtoms(const PlanningScene& scene, const PlanConstraints& constraints) {
  PlanConstraints with_plane = constraints;
  if (std::optional<WorkspaceHalfSpace> plane = TargetPlaneHalfSpace(scene)) with_plane.workspace.push_back(*plane);
  return BuildConstraintAtoms(scene, with_plane);
}

Result<Plan> PlanPbvsFrom(const PlanningScene& scene, const PlanConstraints& constraints, const PlannerOptions& options,
                          const Eigen::Matrix3d& R_initial_camera, const Eigen::Vector3d& t_initial_camera) {
  const Clock::time_point start = Clock::now();
  VSPLAN_CHECK(R_initial_camera.allFinite() && t_initial_camera.allFinite());
  VSPLAN_CHECK((R_initial_camera.transpose() * R_initial_camera - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <
               1e-6);
  const std::vector<ConstraintAtom> atoms = PbvsConstraintAtoms(scene, constraints);
  const int steps = options.horizon_steps;
  const double Ts = options.sample_period_s;
  SolverReport report{"pbvs-qp", "", 0, 0};
  double certification_ms = 0.0;
  const Budget budget{start + std::chrono::microseconds(static_cast<long long>(options.time_limit_ms * 1e3)), &report,
                      &certification_ms};
  std::optional<Attempt> best;
  for (RotationProfile& rotation :
       CandidateProfiles(R_initial_camera, scene.R_initial_desired, constraints, steps, Ts)) {
    const Problem problem = MakeProblem(scene, constraints, atoms, std::move(rotation), t_initial_camera, steps, Ts);
    Attempt attempt = PlanWithProfile(problem, budget);
    const bool better = !best || Succeeded(attempt) ||
                        (attempt.certificate.binding >= 0 && best->certificate.binding >= 0 &&
                         attempt.certificate.smallest_slack() > best->certificate.smallest_slack());
    if (better) best = std::move(attempt);
    if (Succeeded(*best) || best->qp_status == BandedQpStatus::kTimeLimit || Clock::now() > budget.deadline) break;
  }
  Plan plan = PlanOf(*best, report);
  plan.certification_ms = certification_ms;
  plan.planning_ms = MillisecondsSince(start) - certification_ms;
  return plan;
}

Result<Plan> PlanPbvs(const PlanningScene& scene, const PlanConstraints& constraints, const PlannerOptions& options) {
  return PlanPbvsFrom(scene, constraints, options, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
}

}  // namespace vsplan
