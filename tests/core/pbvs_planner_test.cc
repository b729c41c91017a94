// The PBVS planner (Wang–Thunberg–Hu): the closed-form motion between samples
// against quadrature and integration, the certificate against dense sampling
// of the exact motion, the banded QP solver against known answers, and the
// planner's outcomes and error paths.

#include "pbvs_planner.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <thread>

#include "qp_banded.h"
#include "vsplan/core/geometry/rotation.h"
#include "vsplan/core/path/sampled_motion.h"
#include "vsplan/core/planners/plan_camera_motion.h"

namespace vsplan {
namespace {

// Dense sampling of the exact motion: 10^4 instants over the horizon.
constexpr int kDenseSamples = 10000;
// The certified value is a lower bound: dense sampling may find it again but
// never below it, up to the rounding of the evaluation (relative to the
// atom's reference size).
constexpr double kRoundingTolerance = 1e-12;
// The certified bound is within 1e-6 of the reference of the true minimum
// (pbvs_planner.h); sampling every 1e-4 of the horizon misses a smooth
// minimum by far less than that.
constexpr double kTightnessTolerance = 2e-6;

// ---------------------------------------------------------------------------
// Scenes.

// Wang §V as in tests/data/scenarios/pbvs-wang-known-target.json: a planar
// target of six points, the true pose, a 640 x 480 pinhole (f = 400 px), and
// an exact estimate (no correction).
PlanningScene WangScene() {
  PlanningScene scene;
  scene.camera = UnifiedCamera(CameraIntrinsics{400, 400, 320, 240, 0, 0, 640, 480, 0});
  scene.R_initial_desired << 0.7289428202774868, -0.0677011901109853, 0.681218697353104, -0.35091930055737924,
      0.8174593923057728, 0.4567447716475761, -0.5877907869831096, -0.571993610793541, 0.5721235006090414;
  scene.R_initial_desired = NearestRotation(scene.R_initial_desired);
  scene.t_initial_desired = Eigen::Vector3d(-0.40273809825588164, -0.2769854590187909, 0.17629826915028274);
  scene.points_initial = {{0.1759092950666979, 0.15065126848181473, 0.8937897488861447},
                          {0.16236905704450083, 0.3141431469429693, 0.7793910267274364},
                          {0.2852507181083209, 0.09801337339820787, 0.8056211308386783},
                          {0.27171048008612386, 0.26150525185936246, 0.6912224086799701},
                          {0.3945921411499439, 0.04537547831460098, 0.7174525127912119},
                          {0.38105190312774684, 0.20886735677575557, 0.6030537906325036}};
  for (int i = 0; i < static_cast<int>(scene.points_initial.size()); ++i) {
    const Eigen::Vector3d& h = scene.points_initial[i];
    scene.pixels_initial.push_back(*scene.camera.Project(h));
    scene.pixels_desired.push_back(
        *scene.camera.Project(scene.R_initial_desired.transpose() * (h - scene.t_initial_desired)));
    scene.correspondence_index.push_back(i);
    scene.pixel_correction_initial.push_back(Eigen::Vector2d::Zero());
    scene.pixel_correction_desired.push_back(Eigen::Vector2d::Zero());
  }
  scene.metric = true;
  scene.depth_scale = 0.75;
  return scene;
}

PlanConstraints WangConstraints() {
  PlanConstraints constraints;
  constraints.image_margin_px = 5.0;
  constraints.max_linear_speed_mps = 0.5;
  constraints.max_angular_speed_radps = 1.0;
  return constraints;
}

PlannerOptions WangOptions() {
  PlannerOptions options;
  options.method = PlannerMethod::kPbvs;
  options.sample_period_s = 0.02;
  options.horizon_steps = 50;
  return options;
}

// ---------------------------------------------------------------------------
// Independent evaluation of the atoms on the exact motion.

double AtomValue(const PlanningScene& scene, const ConstraintAtom& atom, const MotionPose& pose, double w) {
  const Eigen::Vector3d& t = pose.t_initial_camera;
  switch (atom.kind) {
    case ConstraintKind::kWorkspace:
      return atom.vector_initial.dot(t) - atom.offset_m;
    case ConstraintKind::kObstacle:
      return (t - atom.vector_initial).norm();
    case ConstraintKind::kDepth:
      return (pose.R_initial_camera.transpose() * (scene.points_initial[atom.index] - t)).z();
    default:
      break;
  }
  const std::optional<Eigen::Vector2d> pixel = CorrectedPixel(scene, atom.index, pose.R_initial_camera, t, w);
  if (!pixel) return -atom.reference;
  const CameraIntrinsics& k = scene.camera.intrinsics();
  if (atom.kind == ConstraintKind::kDeadZone) return (*pixel - Eigen::Vector2d(k.cx, k.cy)).norm();
  switch (atom.side) {
    case ImageSide::kLeft:
      return pixel->x();
    case ImageSide::kRight:
      return k.width - 1.0 - pixel->x();
    case ImageSide::kTop:
      return pixel->y();
    case ImageSide::kBottom:
      return k.height - 1.0 - pixel->y();
  }
  return 0.0;
}

std::vector<double> DenseMinima(const SampledMotion& motion, const PlanningScene& scene,
                                const std::vector<ConstraintAtom>& atoms) {
  std::vector<double> minima(atoms.size(), std::numeric_limits<double>::infinity());
  const double duration = MotionDuration(motion);
  for (int j = 0; j <= kDenseSamples; ++j) {
    const double w = static_cast<double>(j) / kDenseSamples;
    const MotionPose pose = PoseAtTime(motion, w * duration);
    for (size_t a = 0; a < atoms.size(); ++a) minima[a] = std::min(minima[a], AtomValue(scene, atoms[a], pose, w));
  }
  return minima;
}

// Never below the certified lower bound; the value found is reached.
void ExpectCertificateMatchesDenseSampling(const PathCertificate& certificate, const std::vector<double>& dense) {
  ASSERT_EQ(certificate.minima.size(), dense.size());
  for (size_t a = 0; a < dense.size(); ++a) {
    const ConstraintMinimum& m = certificate.minima[a];
    SCOPED_TRACE(std::string(ConstraintKindName(m.atom.kind)) + " atom " + std::to_string(a));
    const double reference = m.atom.reference;
    EXPECT_LE(m.lower_bound, m.value);
    if (m.satisfied()) {
      EXPECT_GE(dense[a], m.lower_bound - kRoundingTolerance * reference);
    } else {
      EXPECT_GE(dense[a], m.lower_bound - 1e-6 * reference);  // the branch and bound resolution
    }
    EXPECT_LE(dense[a], m.value + kTightnessTolerance * reference);
  }
}

// ---------------------------------------------------------------------------
// The motion between samples.

// Composite Simpson with 10^5 intervals, summed with Kahan compensation (a
// plain sum of 10^5 terms would carry ~1e-12 relative rounding).
Eigen::Matrix3d SimpsonIntegratedRotation(const Eigen::Vector3d& omega, double tau) {
  constexpr int kIntervals = 100000;  // even
  const double h = tau / kIntervals;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero(), compensation = Eigen::Matrix3d::Zero();
  for (int i = 0; i <= kIntervals; ++i) {
    const double weight = (i == 0 || i == kIntervals) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const Eigen::Matrix3d term = weight * ExpSO3(omega * (i * h)) - compensation;
    const Eigen::Matrix3d next = sum + term;
    compensation = (next - sum) - term;
    sum = next;
  }
  return sum * (h / 3.0);
}

TEST(PbvsMotion, IntegratedRotationMatchesSimpsonQuadrature) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gaussian;
  // Rates from zero and the Taylor branch (|omega| tau < 0.1) to several turns.
  for (double speed : {0.0, 1e-9, 1e-4, 0.5, 4.9, 5.1, 30.0, 300.0}) {
    const Eigen::Vector3d direction(gaussian(rng), gaussian(rng), gaussian(rng));
    const Eigen::Vector3d omega = speed * direction.normalized();
    const double tau = 0.02;
    SCOPED_TRACE("omega tau = " + std::to_string(speed * tau));
    const Eigen::Matrix3d G = IntegratedRotation(omega, tau);
    // Simpson's error is tau h^4 |omega|^4 / 180 (h = tau / 1e5): below 1e-20 tau
    // even at 300 rad/s; what is left is rounding.
    EXPECT_LT((G - SimpsonIntegratedRotation(omega, tau)).norm(), 1e-14 * tau);
  }
}

TEST(PbvsMotion, StepEndEqualsTheIntegratedExactMotion) {
  // t(k+1) = t(k) + B(k) v(k) (Wang (22)) against RK4 on R' = R [omega]x, t' = R v.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d R_k = ExpSO3(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const Eigen::Vector3d t_k(u(rng), u(rng), u(rng));
    const Eigen::Vector3d omega = 3.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Vector3d v_camera(u(rng), u(rng), u(rng));
    const double Ts = 0.05;
    constexpr int kSteps = 2000;
    const double h = Ts / kSteps;
    Eigen::Vector3d t = t_k;
    for (int i = 0; i < kSteps; ++i) {
      // R(s) is exact (constant axis), so RK4 integrates t' = R(s) v alone.
      const auto rate = [&](double s) { return Eigen::Vector3d(R_k * ExpSO3(omega * s) * v_camera); };
      const double s = i * h;
      t += h / 6.0 * (rate(s) + 4.0 * rate(s + 0.5 * h) + rate(s + h));
    }
    const Eigen::Vector3d t_closed_form = t_k + TranslationInputMatrix(R_k, omega, Ts) * v_camera;
    EXPECT_LT((t - t_closed_form).norm(), 1e-13);
  }
}

TEST(PbvsMotion, PoseAtTimeIsContinuousAndHitsTheSamples) {
  const auto plan = PlanPbvs(WangScene(), WangConstraints(), WangOptions());
  ASSERT_TRUE(plan.ok());
  ASSERT_TRUE(plan->motion.has_value());
  const SampledMotion& motion = *plan->motion;
  for (int k = 0; k <= StepCount(motion); ++k) {
    const MotionPose pose = PoseAtTime(motion, k * motion.sample_period_s);
    EXPECT_LT((pose.R_initial_camera - motion.R_initial_camera[k]).norm(), 1e-12);
    EXPECT_LT((pose.t_initial_camera - motion.t_initial_camera[k]).norm(), 1e-12);
    if (k == 0) continue;
    const MotionPose end_of_step = PoseInStep(motion, k - 1, motion.sample_period_s);
    EXPECT_LT((end_of_step.t_initial_camera - motion.t_initial_camera[k]).norm(), 1e-12);
    EXPECT_LT((end_of_step.R_initial_camera - motion.R_initial_camera[k]).norm(), 1e-12);
  }
}

// ---------------------------------------------------------------------------
// Certification of arbitrary sampled motions against dense sampling.

SampledMotion RandomMotion(std::mt19937_64& rng, int steps, double Ts) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SampledMotion motion;
  motion.sample_period_s = Ts;
  motion.R_initial_camera.push_back(Eigen::Matrix3d::Identity());
  motion.t_initial_camera.push_back(Eigen::Vector3d::Zero());
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector3d omega = 0.8 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Vector3d v_camera = 0.15 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Matrix3d& R_k = motion.R_initial_camera.back();
    motion.angular_velocity_camera_radps.push_back(omega);
    motion.linear_velocity_initial_mps.push_back(R_k * v_camera);
    const Eigen::Vector3d t_k = motion.t_initial_camera.back();
    motion.t_initial_camera.push_back(t_k + TranslationInputMatrix(R_k, omega, Ts) * v_camera);
    motion.R_initial_camera.push_back(R_k * ExpSO3(omega * Ts));
  }
  return motion;
}

TEST(PbvsCertification, NeverAboveTheDenselySampledMinimumOnRandomMotions) {
  std::mt19937_64 rng(2024);
  PlanningScene scene = WangScene();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (size_t i = 0; i < scene.points_initial.size(); ++i) {
    scene.pixel_correction_initial[i] = Eigen::Vector2d(u(rng), u(rng));
    scene.pixel_correction_desired[i] = Eigen::Vector2d(u(rng), u(rng));
  }
  PlanConstraints constraints;
  constraints.image_margin_px = 5.0;
  constraints.min_depth_m = 0.2;
  constraints.obstacles.push_back({Eigen::Vector3d(0.05, 0.02, 0.1), 0.03});
  constraints.workspace.push_back({Eigen::Vector3d(0.0, 0.0, -1.0), -0.2});
  const std::vector<ConstraintAtom> atoms = PbvsConstraintAtoms(scene, constraints);
  for (int trial = 0; trial < 10; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const SampledMotion motion = RandomMotion(rng, 8, 0.1);
    const PathCertificate certificate = CertifySampledMotion(motion, scene, atoms);
    ExpectCertificateMatchesDenseSampling(certificate, DenseMinima(motion, scene, atoms));
  }
}

// ---------------------------------------------------------------------------
// The banded QP solver.

TEST(PbvsQp, BandedCholeskyMatchesDense) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 40, b = 5;
  internal::BandedSymmetricMatrix band(n, b);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - b); j <= i; ++j) {
      const double value = i == j ? 10.0 + u(rng) : u(rng);
      band.At(i, j) = value;
      dense(i, j) = dense(j, i) = value;
    }
  Eigen::VectorXd rhs = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
  EXPECT_LT((band.Multiply(rhs) - dense * rhs).norm(), 1e-12);
  Eigen::VectorXd x = rhs;
  ASSERT_TRUE(band.FactorizeCholesky());
  band.SolveInPlace(&x);
  EXPECT_LT((x - dense.ldlt().solve(rhs)).norm(), 1e-12);
}

// min 1/2 |x - c|^2 s.t. x <= 1 elementwise: x = min(c, 1), multipliers
// max(c - 1, 0). The interior point stops at mu <= 1e-9, which leaves an
// O(mu) bias on x (no c_i = 1: a row active with a zero multiplier would
// converge only like sqrt(mu)).
TEST(PbvsQp, ProjectionOntoABoxIsExact) {
  const int n = 6;
  internal::BandedQp qp;
  qp.variables = n;
  qp.bandwidth = 1;
  Eigen::VectorXd c(n);
  c << -2.0, 0.5, 0.9, 1.5, 3.0, 0.0;
  for (int i = 0; i < n; ++i) {
    qp.residuals.AddEntry(i, 1.0);
    qp.residuals.FinishRow(c(i));
    qp.constraints.AddEntry(i, 2.0);  // 2 x_i <= 2: the row scaling must not matter
    qp.constraints.FinishRow(2.0);
  }
  const internal::BandedQpSolution solution = internal::SolveBandedQp(qp, Eigen::VectorXd::Zero(n));
  ASSERT_EQ(solution.status, internal::BandedQpStatus::kOptimal);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(solution.x(i), std::min(c(i), 1.0), 1e-6);
    EXPECT_NEAR(solution.multipliers(i), 0.5 * std::max(c(i) - 1.0, 0.0), 1e-6);  // per unit of the row 2 x <= 2
    EXPECT_LT(solution.elastic(i), 1e-8);
  }
  EXPECT_LT(solution.iterations, 30);
}

// A banded least-squares problem without constraints: the normal equations
// solved in the band agree with a dense QR.
TEST(PbvsQp, UnconstrainedLeastSquaresMatchesDenseQr) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 30, b = 4, rows = 70;
  internal::BandedQp qp;
  qp.variables = n;
  qp.bandwidth = b;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, n);
  Eigen::VectorXd d(rows);
  for (int r = 0; r < rows; ++r) {
    const int first = std::min(n - 1 - b, r * (n - b) / rows);
    for (int j = first; j <= first + b; ++j) {
      J(r, j) = u(rng);
      qp.residuals.AddEntry(j, J(r, j));
    }
    d(r) = u(rng);
    qp.residuals.FinishRow(d(r));
  }
  const internal::BandedQpSolution solution = internal::SolveBandedQp(qp, Eigen::VectorXd::Zero(n));
  ASSERT_EQ(solution.status, internal::BandedQpStatus::kOptimal);
  EXPECT_LT((solution.x - J.colPivHouseholderQr().solve(d)).norm(), 1e-10);
}

// Contradictory rows x >= 1 and x <= -1: the elastic form returns the least
// l1 violation (x anywhere in [-1, 1] breaks them by 2 in total; the
// objective picks x = 0) and reports the broken rows.
TEST(PbvsQp, InfeasibleRowsShowAsElasticViolation) {
  internal::BandedQp qp;
  qp.variables = 1;
  qp.residuals.AddEntry(0, 1.0);
  qp.residuals.FinishRow(0.0);
  qp.constraints.AddEntry(0, -1.0);
  qp.constraints.FinishRow(-1.0);
  qp.constraints.AddEntry(0, 1.0);
  qp.constraints.FinishRow(-1.0);
  const internal::BandedQpSolution solution = internal::SolveBandedQp(qp, Eigen::VectorXd::Constant(1, 5.0));
  ASSERT_EQ(solution.status, internal::BandedQpStatus::kOptimal);
  EXPECT_NEAR(solution.x(0), 0.0, 1e-6);
  EXPECT_NEAR(solution.elastic.sum(), 2.0, 1e-6);
}

// ---------------------------------------------------------------------------
// The planner on Wang's §V scene.

TEST(PbvsPlanner, WangExampleIsCertifiedAndEndsAtTheDesiredPose) {
  const PlanningScene scene = WangScene();
  const PlanConstraints constraints = WangConstraints();
  const auto plan = PlanPbvs(scene, constraints, WangOptions());
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  EXPECT_EQ(plan->status, PlanStatus::kCertified) << plan->solver.status;
  EXPECT_EQ(plan->method, PlannerMethod::kPbvs);
  EXPECT_EQ(plan->solver.name, "pbvs-qp");
  EXPECT_EQ(plan->solver.status, "optimal");
  EXPECT_GT(plan->solver.iterations, 0);
  ASSERT_TRUE(plan->motion.has_value());
  const SampledMotion& motion = *plan->motion;
  ASSERT_EQ(StepCount(motion), 50);
  EXPECT_EQ(motion.t_initial_camera.front(), Eigen::Vector3d::Zero());
  EXPECT_LT((motion.t_initial_camera.back() - scene.t_initial_desired).norm(), 1e-12);
  EXPECT_LT((motion.R_initial_camera.back() - scene.R_initial_desired).norm(), 1e-12);
  // The held-twist motion itself lands on the desired pose.
  const MotionPose end = PoseAtTime(motion, MotionDuration(motion));
  EXPECT_LT((end.t_initial_camera - scene.t_initial_desired).norm(), 1e-9);
  EXPECT_LT((end.R_initial_camera - scene.R_initial_desired).norm(), 1e-9);
  for (int k = 0; k < StepCount(motion); ++k) {
    EXPECT_LE(LinearVelocityCamera(motion, k).cwiseAbs().maxCoeff(), 0.5 * (1 + 1e-9));
    EXPECT_LE(motion.angular_velocity_camera_radps[k].cwiseAbs().maxCoeff(), 1.0 * (1 + 1e-9));
  }
  // A planar target: the plane-side condition is the last atom.
  ASSERT_TRUE(TargetPlaneHalfSpace(scene).has_value());
  EXPECT_EQ(plan->certificate.minima.back().atom.kind, ConstraintKind::kWorkspace);
  const std::vector<ConstraintAtom> atoms = PbvsConstraintAtoms(scene, constraints);
  ASSERT_EQ(plan->certificate.minima.size(), atoms.size());
  ExpectCertificateMatchesDenseSampling(plan->certificate, DenseMinima(motion, scene, atoms));
  const auto image = plan->certificate.SmallestOfKind(ConstraintKind::kImage);
  ASSERT_TRUE(image.has_value());
  EXPECT_GE(image->value, 5.0);
}

TEST(PbvsPlanner, RotationIsAboutTheFixedAxisAtOneRate) {
  const PlanningScene scene = WangScene();
  const auto plan = PlanPbvs(scene, WangConstraints(), WangOptions());
  ASSERT_TRUE(plan.ok());
  const SampledMotion& motion = *plan->motion;
  const Eigen::Vector3d theta_u = LogSO3(scene.R_initial_desired);
  const Eigen::Vector3d expected = theta_u / MotionDuration(motion);  // the uniform rate of profile 1
  for (const Eigen::Vector3d& omega : motion.angular_velocity_camera_radps) EXPECT_LT((omega - expected).norm(), 1e-12);
}

TEST(PbvsPlanner, ShortHorizonsAndOneStepWork) {
  const PlanningScene scene = WangScene();
  PlanConstraints constraints = WangConstraints();
  constraints.max_linear_speed_mps.reset();
  constraints.max_angular_speed_radps.reset();
  for (int steps : {1, 2, 3, 5}) {
    SCOPED_TRACE("steps " + std::to_string(steps));
    PlannerOptions options = WangOptions();
    options.horizon_steps = steps;
    const auto plan = PlanPbvs(scene, constraints, options);
    ASSERT_TRUE(plan.ok());
    ASSERT_TRUE(plan->motion.has_value());
    EXPECT_LT((plan->motion->t_initial_camera.back() - scene.t_initial_desired).norm(), 1e-12);
    const std::vector<ConstraintAtom> atoms = PbvsConstraintAtoms(scene, constraints);
    ExpectCertificateMatchesDenseSampling(plan->certificate, DenseMinima(*plan->motion, scene, atoms));
  }
}

TEST(PbvsPlanner, TooSlowForTheHorizonIsInfeasible) {
  PlanConstraints constraints = WangConstraints();
  constraints.max_linear_speed_mps = 0.1;  // 0.4 m along x in 1 s needs 0.4 m/s
  const auto plan = PlanPbvs(WangScene(), constraints, WangOptions());
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->status, PlanStatus::kInfeasible);
  EXPECT_EQ(plan->solver.status, "speed_bound");
}

TEST(PbvsPlanner, AnAngularBoundThatCannotCompleteTheRotationIsReported) {
  PlanConstraints constraints = WangConstraints();
  constraints.max_angular_speed_radps = 0.2;  // theta = 0.98 rad needs 0.75 rad/s on the worst axis
  const auto plan = PlanPbvs(WangScene(), constraints, WangOptions());
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->status, PlanStatus::kInfeasible);
  EXPECT_EQ(plan->solver.status, "rotation_incomplete");
  ASSERT_TRUE(plan->motion.has_value());
  for (const Eigen::Vector3d& omega : plan->motion->angular_velocity_camera_radps)
    EXPECT_LE(omega.cwiseAbs().maxCoeff(), 0.2 * (1 + 1e-12));
}

TEST(PbvsPlanner, AnImpossibleMarginIsInfeasibleWithTheBindingImageAtom) {
  PlanConstraints constraints = WangConstraints();
  constraints.image_margin_px = 200.0;  // the desired view has features nearer the border
  const auto plan = PlanPbvs(WangScene(), constraints, WangOptions());
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->status, PlanStatus::kInfeasible);
  ASSERT_GE(plan->certificate.binding, 0);
  EXPECT_EQ(plan->certificate.minima[plan->certificate.binding].atom.kind, ConstraintKind::kImage);
}

TEST(PbvsPlanner, TimeLimitIsReported) {
  PlannerOptions options = WangOptions();
  options.time_limit_ms = 1e-6;
  const auto plan = PlanPbvs(WangScene(), WangConstraints(), options);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->status, PlanStatus::kTimeLimit);
}

TEST(PbvsPlanner, ReplanningFromAPoseOnThePlanReachesTheGoal) {
  const PlanningScene scene = WangScene();
  const auto first = PlanPbvs(scene, WangConstraints(), WangOptions());
  ASSERT_TRUE(first.ok());
  const SampledMotion& motion = *first->motion;
  PlannerOptions options = WangOptions();
  options.horizon_steps = 30;
  const auto again =
      PlanPbvsFrom(scene, WangConstraints(), options, motion.R_initial_camera[20], motion.t_initial_camera[20]);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->status, PlanStatus::kCertified);
  EXPECT_LT((again->motion->R_initial_camera.front() - motion.R_initial_camera[20]).norm(), 1e-15);
  EXPECT_LT((again->motion->t_initial_camera.back() - scene.t_initial_desired).norm(), 1e-12);
  // The same rotation rate: the remaining angle over the remaining time.
  EXPECT_LT((again->motion->angular_velocity_camera_radps[0] - motion.angular_velocity_camera_radps[20]).norm(), 1e-9);
}

// Chaumette's conundrum: a 180 degree turn about the optical axis in front
// of a wide planar target. Turning in place would push the corner features
// out of the 640 x 480 image at 90 degrees; the QP must back the camera off
// and return (image constraints active in the middle of the horizon).
PlanningScene ConundrumScene() {
  PlanningScene scene = WangScene();
  scene.R_initial_desired = ExpSO3(Eigen::Vector3d(0.0, 0.0, 3.14159));
  scene.t_initial_desired = Eigen::Vector3d::Zero();
  scene.points_initial.clear();
  for (double x : {-0.7, 0.0, 0.7})
    for (double y : {-0.5, 0.5}) scene.points_initial.push_back({x, y, 1.0});
  scene.pixels_initial.clear();
  scene.pixels_desired.clear();
  for (const Eigen::Vector3d& h : scene.points_initial) {
    scene.pixels_initial.push_back(*scene.camera.Project(h));
    scene.pixels_desired.push_back(*scene.camera.Project(scene.R_initial_desired.transpose() * h));
  }
  scene.depth_scale = 1.0;
  return scene;
}

double SmallestCameraZ(const SampledMotion& motion) {
  double z = 0.0;
  for (const Eigen::Vector3d& t : motion.t_initial_camera) z = std::min(z, t.z());
  return z;
}

TEST(PbvsPlanner, ConundrumBacksOffAndIsCertifiedForEveryInstant) {
  const PlanningScene scene = ConundrumScene();
  PlanConstraints constraints;
  constraints.image_margin_px = 5.0;
  const auto plan = PlanPbvs(scene, constraints, WangOptions());
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->status, PlanStatus::kCertified) << plan->solver.status;
  const SampledMotion& motion = *plan->motion;
  EXPECT_LT(SmallestCameraZ(motion), -0.3);  // backs off
  EXPECT_GT(SmallestCameraZ(motion), -1.0);  // but not further than it must
  const auto image = plan->certificate.SmallestOfKind(ConstraintKind::kImage);
  ASSERT_TRUE(image.has_value());
  EXPECT_GT(image->w, 0.1);  // the binding instant is inside the horizon
  EXPECT_LT(image->w, 0.9);
  EXPECT_LT(image->value - constraints.image_margin_px, 2.0 * kPbvsImageTighteningPx);  // active, up to the tightening
  ExpectCertificateMatchesDenseSampling(plan->certificate,
                                        DenseMinima(motion, scene, PbvsConstraintAtoms(scene, constraints)));
}

// With 5 steps of 0.2 s the features swing far between samples: the QP's
// sample constraints alone leave violations inside the steps, and the
// exchange rounds add those instants until the whole motion is certified.
TEST(PbvsPlanner, CoarseStepsAreCertifiedThroughExchangeRounds) {
  const PlanningScene scene = ConundrumScene();
  PlanConstraints constraints;
  constraints.image_margin_px = 5.0;
  PlannerOptions options = WangOptions();
  options.horizon_steps = 5;
  options.sample_period_s = 0.2;
  const auto plan = PlanPbvs(scene, constraints, options);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->status, PlanStatus::kCertified) << plan->solver.status;
  EXPECT_GE(plan->solver.solves, 2);
  ExpectCertificateMatchesDenseSampling(plan->certificate,
                                        DenseMinima(*plan->motion, scene, PbvsConstraintAtoms(scene, constraints)));
}

// A long horizon: cond(J^T J) of the jerk cost is ~1e12 at N = 300, where a
// solver that forms J^T J x loses the smooth components of the solution (it
// backed the camera off by 40 m); the factored residuals keep it at the
// same ~0.6 m as for N = 50.
TEST(PbvsPlanner, LongHorizonsKeepTheirAccuracy) {
  const PlanningScene scene = ConundrumScene();
  PlanConstraints constraints;
  constraints.image_margin_px = 5.0;
  PlannerOptions options = WangOptions();
  options.horizon_steps = 300;
  const auto plan = PlanPbvs(scene, constraints, options);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->status, PlanStatus::kCertified) << plan->solver.status;
  EXPECT_EQ(plan->solver.status, "optimal");
  EXPECT_LT(SmallestCameraZ(*plan->motion), -0.3);
  EXPECT_GT(SmallestCameraZ(*plan->motion), -1.0);
}

// An obstacle next to the middle of the path: its sphere is replaced by
// tangent half-spaces (moved to each new path), and the certificate holds
// the clearance for every instant.
TEST(PbvsPlanner, ObstacleOnThePathIsAvoidedForEveryInstant) {
  const PlanningScene scene = WangScene();
  PlanConstraints constraints = WangConstraints();
  const Eigen::Vector3d center = 0.5 * scene.t_initial_desired + Eigen::Vector3d(0.0, 0.01, 0.0);
  constraints.obstacles.push_back({center, 0.1});
  const auto plan = PlanPbvs(scene, constraints, WangOptions());
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->status, PlanStatus::kCertified) << plan->solver.status;
  const auto clearance = plan->certificate.SmallestOfKind(ConstraintKind::kObstacle);
  ASSERT_TRUE(clearance.has_value());
  EXPECT_GE(clearance->value, 0.1);
  ExpectCertificateMatchesDenseSampling(plan->certificate,
                                        DenseMinima(*plan->motion, scene, PbvsConstraintAtoms(scene, constraints)));
}

// ---------------------------------------------------------------------------
// The occlusion half-space.

TEST(PbvsPlanner, TargetPlaneHalfSpaceOfAPlanarTarget) {
  const PlanningScene scene = WangScene();
  const std::optional<WorkspaceHalfSpace> plane = TargetPlaneHalfSpace(scene);
  ASSERT_TRUE(plane.has_value());
  EXPECT_NEAR(plane->normal_initial.norm(), 1.0, 1e-12);
  for (const Eigen::Vector3d& h : scene.points_initial)
    EXPECT_NEAR(plane->normal_initial.dot(h), plane->offset_m, 1e-9);
  EXPECT_GT(plane->normal_initial.dot(Eigen::Vector3d::Zero()) - plane->offset_m, 0.0);  // initial camera in front
  EXPECT_GT(plane->normal_initial.dot(scene.t_initial_desired) - plane->offset_m, 0.0);  // so is the desired one
  PlanningScene bumpy = scene;
  bumpy.points_initial[2].z() += 0.05;
  EXPECT_FALSE(TargetPlaneHalfSpace(bumpy).has_value());
}

// ---------------------------------------------------------------------------
// Errors.

// Invalid input is refused by the one validation before planning
// (ValidatePlanningInput, through PlanCameraMotion), with the field named.
TEST(PbvsPlanner, NonMetricScenesAreUnsupported) {
  PlanningScene scene = WangScene();
  scene.metric = false;
  auto plan = PlanCameraMotion(scene, WangConstraints(), WangOptions());
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.error().code, ErrorCode::kMethodUnsupported);
  EXPECT_EQ(plan.error().field, "/planner/method");
  EXPECT_NE(plan.error().message.find("target_model"), std::string::npos);
  scene = WangScene();
  scene.bearing_only = true;
  plan = PlanCameraMotion(scene, WangConstraints(), WangOptions());
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.error().code, ErrorCode::kMethodUnsupported);
}

TEST(PbvsPlanner, NonPinholeCamerasAreUnsupported) {
  PlanningScene scene = WangScene();
  scene.camera = UnifiedCamera(CameraIntrinsics{400, 400, 320, 240, 0, 0.8, 640, 480, 0});
  const auto plan = PlanCameraMotion(scene, WangConstraints(), WangOptions());
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.error().code, ErrorCode::kMethodUnsupported);
}

TEST(PbvsPlanner, BadHorizonOrSamplePeriodIsInvalid) {
  for (int steps : {0, -3, 1001}) {
    PlannerOptions options = WangOptions();
    options.horizon_steps = steps;
    const auto plan = PlanCameraMotion(WangScene(), WangConstraints(), options);
    ASSERT_FALSE(plan.ok());
    EXPECT_EQ(plan.error().code, ErrorCode::kInvalidPlannerOptions);
    EXPECT_EQ(plan.error().field, "/planner/horizon_steps");
  }
  for (double period : {0.0, -0.02, std::numeric_limits<double>::quiet_NaN()}) {
    PlannerOptions options = WangOptions();
    options.sample_period_s = period;
    const auto plan = PlanCameraMotion(WangScene(), WangConstraints(), options);
    ASSERT_FALSE(plan.ok());
    EXPECT_EQ(plan.error().code, ErrorCode::kInvalidPlannerOptions);
  }
}

TEST(PbvsPlanner, InvalidConstraintsKeepTheirCode) {
  PlanConstraints constraints = WangConstraints();
  constraints.max_linear_speed_mps = -1.0;
  const auto plan = PlanCameraMotion(WangScene(), constraints, WangOptions());
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.error().code, ErrorCode::kInvalidConstraint);
  EXPECT_EQ(plan.error().field, "/constraints/max_linear_speed_mps");
}

// No lock and no global state: plans made concurrently are bitwise the ones
// made alone.
TEST(PbvsPlanner, ConcurrentPlansAreIdenticalToSerialOnes) {
  const PlanningScene scene = ConundrumScene();
  PlanConstraints constraints;
  constraints.image_margin_px = 5.0;
  const auto serial = PlanPbvs(scene, constraints, WangOptions());
  ASSERT_TRUE(serial.ok());
  std::vector<std::optional<Plan>> plans(4);
  std::vector<std::thread> threads;
  for (auto& plan : plans)
    threads.emplace_back([&] {
      auto result = PlanPbvs(scene, constraints, WangOptions());
      if (result.ok()) plan = std::move(result).value();
    });
  for (std::thread& thread : threads) thread.join();
  for (const auto& plan : plans) {
    ASSERT_TRUE(plan.has_value());
    ASSERT_TRUE(plan->motion.has_value());
    EXPECT_EQ(plan->solver.iterations, serial->solver.iterations);
    for (size_t k = 0; k < plan->motion->t_initial_camera.size(); ++k)
      EXPECT_EQ(plan->motion->t_initial_camera[k], serial->motion->t_initial_camera[k]);
  }
}

// ---------------------------------------------------------------------------
// Speed (the target: N = 50 under 20 ms median).

TEST(PbvsPlanner, WangExampleTakesUnderTwentyMillisecondsMedian) {
  const PlanningScene scene = WangScene();
  std::vector<double> ms;
  int iterations = 0;
  for (int run = 0; run < 21; ++run) {
    const auto start = std::chrono::steady_clock::now();
    const auto plan = PlanPbvs(scene, WangConstraints(), WangOptions());
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    ASSERT_TRUE(plan.ok());
    iterations = plan->solver.iterations;
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  const double median = ms[ms.size() / 2];
  RecordProperty("median_ms", std::to_string(median));
  RecordProperty("iterations", iterations);
  EXPECT_LT(median, 20.0);
}

}  // namespace
}  // namespace vsplan
