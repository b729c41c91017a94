// The SOS planner (sos_planner.h) and its Gram matrices (sos_gram.h).
//
// References the tests compare against, none of them the planner's own
// arithmetic: polynomials with known Lukács forms; the exact minima of
// interval_minimum.h (MinimumOfRatio) and constraint_atoms.h (AtomMinima,
// EvaluateAtoms, the corrected pixel of Chesi (28)); the independent
// certificate CertifyPath; dense sampling of the path.

#include "sos_planner.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <random>
#include <thread>

#include "interval_minimum.h"
#include "sos_gram.h"
#include "vsplan/core/certify/constraint_atoms.h"
#include "vsplan/core/certify/path_certificate.h"
#include "vsplan/core/planners/estimate_and_plan.h"
#include "vsplan/core/planners/plan_camera_motion.h"
#include "vsplan/core/scene/planning_scene.h"

namespace vsplan {
namespace {

// A Gram matrix may be this far below zero relative to its largest entry:
// CSDP stops at a relative infeasibility and gap of 1e-8.
constexpr double kGramEigenvalueTolerance = 1e-8;
// The identities are rebuilt from the returned path in double: a few
// roundings of O(1) coefficients, amplified by the binomials of degree <= 9.
constexpr double kResidualTolerance = 1e-6;
// CSDP's optimum against an exact minimum (relative accuracy 1e-8 of O(1)
// objectives, with margin).
constexpr double kSolverTolerance = 1e-6;

// ---------------------------------------------------------------------------
// Gram matrices.

Polynomial SeededPolynomial(int degree, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> coefficients(degree + 1);
  for (double& c : coefficients) c = uniform(*rng);
  return Polynomial(coefficients);
}

double MaxCoefficientDifference(const Polynomial& a, const Polynomial& b) { return (a - b).MaxAbsCoefficient(); }

TEST(SosGramTest, ShapesFollowTheLukacsDegrees) {
  for (const auto& [degree, size_0, size_1] :
       {std::tuple{0, 1, 0}, std::tuple{1, 1, 1}, std::tuple{2, 2, 1}, std::tuple{5, 3, 3}, std::tuple{8, 5, 4}}) {
    const LukacsShape shape = LukacsShapeOf(degree);
    EXPECT_EQ(shape.size_0, size_0) << degree;
    EXPECT_EQ(shape.size_1, size_1) << degree;
  }
}

TEST(SosGramTest, KnownLukacsForms) {
  // (w - 0.3)^2 = ((1 - w) (-0.3) + w 0.7)^2: G0 = v v^T in the basis (1 - w, w).
  const Eigen::Vector2d v(-0.3, 0.7);
  EXPECT_LT(MaxCoefficientDifference(LukacsPolynomial(2, v * v.transpose(), Eigen::MatrixXd::Zero(1, 1)),
                                     Polynomial::FromRoots({0.3, 0.3})),
            1e-15);
  // w (1 - w) = 0 + w (1 - w) * 1.
  EXPECT_LT(MaxCoefficientDifference(LukacsPolynomial(2, Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Ones(1, 1)),
                                     Polynomial({0.0, 1.0, -1.0})),
            1e-15);
  // Odd degree: 2 w + 3 (1 - w) = 3 - w.
  EXPECT_LT(MaxCoefficientDifference(
                LukacsPolynomial(1, 2.0 * Eigen::MatrixXd::Ones(1, 1), 3.0 * Eigen::MatrixXd::Ones(1, 1)),
                Polynomial({3.0, -1.0})),
            1e-15);
}

TEST(SosGramTest, ScaledBernsteinCoefficientsOfKnownPolynomials) {
  // 1 = (w + (1 - w))^d: b_s = C(d, s); w: b_s = C(d - 1, s - 1).
  const std::vector<double> one = ScaledBernsteinCoefficients(Polynomial({1.0}), 4);
  EXPECT_EQ(one, (std::vector<double>{1, 4, 6, 4, 1}));
  const std::vector<double> w = ScaledBernsteinCoefficients(Polynomial({0.0, 1.0}), 4);
  EXPECT_EQ(w, (std::vector<double>{0, 1, 3, 3, 1}));
}

TEST(SosGramTest, ParticularGramRepresentsThePolynomial) {
  std::mt19937_64 rng(7);
  for (int degree = 0; degree <= 9; ++degree) {
    for (int trial = 0; trial < 5; ++trial) {
      const Polynomial p = SeededPolynomial(degree, &rng);
      const LukacsShape shape = LukacsShapeOf(degree);
      Eigen::MatrixXd G0 = Eigen::MatrixXd::Zero(shape.size_0, shape.size_0);
      Eigen::MatrixXd G1 = Eigen::MatrixXd::Zero(shape.size_1, shape.size_1);
      AddGramEntries(ParticularGram(shape, p), 1.0, &G0, &G1);
      EXPECT_LT(MaxCoefficientDifference(LukacsPolynomial(degree, G0, G1), p), 1e-12) << degree;
    }
  }
}

TEST(SosGramTest, KernelHasTheSmrDimensionAndRepresentsZero) {
  for (int degree = 0; degree <= 9; ++degree) {
    const LukacsShape shape = LukacsShapeOf(degree);
    const auto basis = GramNullspaceBasis(shape);
    const int entries = shape.size_0 * (shape.size_0 + 1) / 2 + shape.size_1 * (shape.size_1 + 1) / 2;
    EXPECT_EQ(static_cast<int>(basis.size()), entries - (degree + 1)) << degree;  // Chesi (11), two matrices
    // Each element represents zero; together they are independent.
    const int n0 = shape.size_0, n1 = shape.size_1;
    Eigen::MatrixXd flattened(basis.size(), n0 * n0 + n1 * n1);
    for (size_t l = 0; l < basis.size(); ++l) {
      Eigen::MatrixXd G0 = Eigen::MatrixXd::Zero(n0, n0), G1 = Eigen::MatrixXd::Zero(n1, n1);
      AddGramEntries(basis[l], 1.0, &G0, &G1);
      EXPECT_LT(LukacsPolynomial(degree, G0, G1).MaxAbsCoefficient(), 1e-15) << degree;
      flattened.row(l) << G0.reshaped().transpose(), G1.reshaped().transpose();
    }
    if (!basis.empty()) {
      EXPECT_EQ(flattened.fullPivLu().rank(), static_cast<int>(basis.size())) << degree;
    }
  }
}

// ---------------------------------------------------------------------------
// Scenes.

CameraIntrinsics Pinhole() { return CameraIntrinsics{800, 800, 320, 240, 0, 0, 640, 480, 0}; }

// A metric scene seen without noise, the measured pixels off the projections
// by a fraction of a pixel so that Chesi (28)'s correction is not zero.
PlanningScene MakeScene(const CameraIntrinsics& intrinsics, const std::vector<Eigen::Vector3d>& points_initial,
                        const Eigen::Matrix3d& R_initial_desired, const Eigen::Vector3d& t_initial_desired,
                        bool metric = true) {
  const UnifiedCamera camera(intrinsics);
  EstimationProblem problem;
  problem.camera = intrinsics;
  RelativePoseEstimate estimate;
  estimate.R_initial_desired = R_initial_desired;
  estimate.t_initial_desired = t_initial_desired;
  estimate.metric = metric;
  estimate.points_initial = points_initial;
  for (const Eigen::Vector3d& h : points_initial) {
    problem.pixels_initial.push_back(*camera.Project(h) + Eigen::Vector2d(0.7, -0.4));
    const Eigen::Vector3d h_desired = R_initial_desired.transpose() * (h - t_initial_desired);
    problem.pixels_desired.push_back(*camera.Project(h_desired) + Eigen::Vector2d(-0.5, 0.3));
    estimate.inliers.push_back(true);
  }
  estimate.num_inliers = static_cast<int>(points_initial.size());
  return MakePlanningScene(problem, estimate);
}

// Nine points about 1 m ahead; the desired camera turned 8 degrees back to
// them from 17 cm aside: the straight line keeps everything in view.
PlanningScene GentleScene() {
  std::vector<Eigen::Vector3d> points;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) points.emplace_back(0.1 * i, 0.08 * j, 1.0 + 0.05 * (i + j));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-8.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return MakeScene(Pinhole(), points, R, Eigen::Vector3d(0.15, -0.05, 0.08));
}

// The geometry of the public pinhole-visibility scenario, without noise: the
// straight line leaves the image.
PlanningScene VisibilityScene() {
  const CameraIntrinsics k{
      734.5982795542639, 746.3702815519373, 311.41747859245754, 254.44405353899708, 0, 0, 640, 480, 0};
  const std::vector<Eigen::Vector3d> points{{0.24251179698948197, -0.09277288327627967, 0.9835071115135697},
                                            {0.07117735868084439, -0.007963669119238438, 1.0056723939746577},
                                            {0.014793058119767721, -0.21200654017015355, 1.0117981917344885},
                                            {-0.002763888145564386, -0.13175233724764177, 0.9562337502826935},
                                            {0.12728677811802439, 0.00029055298567619986, 0.892489216840542},
                                            {0.17700380499163226, -0.12436225640172713, 0.9880442599167394},
                                            {0.03182598125867328, -0.07581625544894693, 0.9762203446431946},
                                            {0.08265384595322697, 0.01943152206341086, 0.9144847597034609},
                                            {0.0624454144293725, -0.21034794878363805, 0.8976863393484893}};
  Eigen::Matrix3d R;
  R << -0.25484943991595255, -0.16336485671145157, -0.9530811542393294, 0.18730869549132484, -0.9752978885469586,
      0.11708749373516708, -0.9486660189802646, -0.14868070549836498, 0.2791537788471527;
  return MakeScene(k, points, R, Eigen::Vector3d(0.890606284270981, -0.21783641842886045, 0.6683297970077859));
}

PlannerOptions SosOptions(int translation_degree) {
  PlannerOptions options;
  options.method = PlannerMethod::kSos;
  options.translation_degree = translation_degree;
  return options;
}

PlanConstraints ImageMargin(double margin_px) {
  PlanConstraints constraints;
  constraints.image_margin_px = margin_px;
  return constraints;
}

// The smallest exact weighted margin min_w constraint / weight over atoms.
double SmallestExactRatio(const SosCertificate& sos) {
  double smallest = 1e300;
  for (const SosConstraintCertificate& c : sos.constraints)
    smallest = std::min(smallest, MinimumOfRatio(c.constraint, c.weight).value);
  return smallest;
}

bool EveryAtomHolds(const PathCertificate& certificate) {
  return std::all_of(certificate.minima.begin(), certificate.minima.end(),
                     [](const ConstraintMinimum& m) { return m.value >= m.atom.required; });
}

double GramScale(const SosConstraintCertificate& c) {
  return std::max({1.0, c.gram_0.cwiseAbs().maxCoeff(), c.gram_1.size() ? c.gram_1.cwiseAbs().maxCoeff() : 0.0});
}

// Every Gram matrix PSD, every identity exact, recomputed here.
void ExpectValidSosCertificate(const SosCertificate& sos) {
  for (const SosConstraintCertificate& c : sos.constraints) {
    SCOPED_TRACE("atom " + std::to_string(c.atom));
    for (const Eigen::MatrixXd* G : {&c.gram_0, &c.gram_1}) {
      if (G->size() == 0) continue;
      EXPECT_LT((*G - G->transpose()).norm(), 1e-15);
      const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(*G).eigenvalues()(0);
      EXPECT_GE(smallest, -kGramEigenvalueTolerance * GramScale(c));
    }
    const Polynomial identity = c.constraint - sos.margin * c.weight;
    EXPECT_LE(MaxCoefficientDifference(LukacsPolynomial(c.degree, c.gram_0, c.gram_1), identity),
              kResidualTolerance * (1.0 + identity.MaxAbsCoefficient()));
    // What the identity claims, checked exactly: constraint >= margin weight.
    EXPECT_GE(MinimumOfRatio(c.constraint, c.weight).value, sos.margin - 1e-12);
  }
}

// ---------------------------------------------------------------------------
// No decision variables (tau = 1): the program only certifies the straight
// line, and since the Lukács form is exact, the SOS margin is the exact
// minimum, and a certificate (margin >= 0) exists iff every constraint holds.

TEST(SosPlannerTest, StraightLineFeasibleMarginIsTheExactMinimum) {
  const PlanningScene scene = GentleScene();
  const PlanConstraints constraints = ImageMargin(5.0);
  SosCertificate sos;
  const Result<Plan> plan = PlanSos(scene, constraints, SosOptions(1), &sos);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  const CameraPath line(scene.R_initial_desired, scene.t_initial_desired, 1, 1);
  const std::vector<AtomMinimum> exact = AtomMinima(line, scene, BuildConstraintAtoms(scene, constraints));
  EXPECT_EQ(plan->status, PlanStatus::kCertified);
  EXPECT_TRUE(EveryAtomHolds(CertifyAtoms(BuildConstraintAtoms(scene, constraints), exact)));
  EXPECT_GT(sos.margin, 0.0);
  EXPECT_NEAR(sos.program_margin, SmallestExactRatio(sos), kSolverTolerance);
  EXPECT_NEAR(sos.margin + kSosCertificateBackoff, SmallestExactRatio(sos), 1e-12);
  ExpectValidSosCertificate(sos);
  // The returned path is the straight line.
  for (double w : {0.25, 0.5, 0.75})
    EXPECT_LT((plan->path->t_initial_camera(w) - w * scene.t_initial_desired).norm(), 1e-15);
}

TEST(SosPlannerTest, StraightLineInfeasibleHasANegativeMarginAtTheBrokenAtom) {
  const PlanningScene scene = VisibilityScene();
  const PlanConstraints constraints = ImageMargin(5.0);
  SosCertificate sos;
  const Result<Plan> plan = PlanSos(scene, constraints, SosOptions(1), &sos);
  ASSERT_TRUE(plan.ok());
  const std::vector<ConstraintAtom> atoms = BuildConstraintAtoms(scene, constraints);
  const std::vector<AtomMinimum> exact = AtomMinima(*plan->path, scene, atoms);
  EXPECT_EQ(plan->status, PlanStatus::kInfeasible);
  EXPECT_FALSE(EveryAtomHolds(CertifyAtoms(atoms, exact)));
  EXPECT_LT(sos.margin, 0.0);
  EXPECT_NEAR(sos.program_margin, SmallestExactRatio(sos), kSolverTolerance);
  ExpectValidSosCertificate(sos);
  // The atoms with a negative weighted margin are exactly those that break.
  for (const SosConstraintCertificate& c : sos.constraints) {
    const bool broken = exact[c.atom].value < atoms[c.atom].required;
    EXPECT_EQ(MinimumOfRatio(c.constraint, c.weight).value < 0.0, broken) << "atom " << c.atom;
  }
}

TEST(SosPlannerTest, WorkspaceAndDepthMarginsAreTheNormalizedSlacks) {
  const PlanningScene scene = GentleScene();
  PlanConstraints constraints = ImageMargin(5.0);
  constraints.min_depth_m = 0.5;
  // A half-space the desired pose sits 2 cm outside of: x <= 0.13.
  constraints.workspace.push_back({Eigen::Vector3d(-1.0, 0.0, 0.0), -0.13});
  SosCertificate sos;
  const Result<Plan> plan = PlanSos(scene, constraints, SosOptions(1), &sos);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->status, PlanStatus::kInfeasible);
  for (const SosConstraintCertificate& c : sos.constraints) {
    const ConstraintMinimum& m = plan->certificate.minima[c.atom];
    if (m.atom.kind != ConstraintKind::kWorkspace && m.atom.kind != ConstraintKind::kDepth) continue;
    const double value_slack = NormalizedSlack(m.atom, m.value);
    EXPECT_NEAR(MinimumOfRatio(c.constraint, c.weight).value, value_slack, 1e-12) << "atom " << c.atom;
    EXPECT_LE(m.slack(), value_slack) << "atom " << c.atom;  // the certified slack is a lower bound
  }
  const std::optional<ConstraintMinimum> workspace = plan->certificate.SmallestOfKind(ConstraintKind::kWorkspace);
  ASSERT_TRUE(workspace.has_value());
  EXPECT_NEAR(workspace->value, -0.02, 1e-12);
  EXPECT_NEAR(sos.program_margin, NormalizedSlack(workspace->atom, workspace->value),
              kSolverTolerance);  // the binding atom
}

// ---------------------------------------------------------------------------
// Planning.

TEST(SosPlannerTest, RepairsVisibilityWithAValidCertificate) {
  const PlanningScene scene = VisibilityScene();
  const PlanConstraints constraints = ImageMargin(5.0);
  SosCertificate sos;
  const Result<Plan> plan = PlanSos(scene, constraints, SosOptions(2), &sos);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->status, PlanStatus::kCertified) << plan->solver.status;
  EXPECT_EQ(plan->method, PlannerMethod::kSos);
  EXPECT_EQ(plan->solver.name, "csdp");
  EXPECT_GT(plan->solver.iterations, plan->solver.solves);
  EXPECT_EQ(plan->path->rotation_degree(), 1);
  EXPECT_EQ(plan->path->translation_degree(), 2);
  const std::vector<ConstraintAtom> atoms = BuildConstraintAtoms(scene, constraints);
  const PathCertificate independent = CertifyPath(*plan->path, scene, atoms);
  EXPECT_TRUE(independent.certified);
  EXPECT_GE(sos.margin, 0.0);
  ASSERT_EQ(sos.constraints.size(), atoms.size());
  ExpectValidSosCertificate(sos);
  EXPECT_EQ(*plan->sos_min_gram_eigenvalue, sos.min_gram_eigenvalue);
  EXPECT_GT(sos.min_gram_eigenvalue, 0.0);  // strictly inside: kSosCertificateBackoff
  EXPECT_EQ(*plan->sos_max_residual, sos.max_residual);
  EXPECT_LT(sos.max_residual, 1e-10);
  EXPECT_NEAR(sos.program_margin, sos.margin + kSosCertificateBackoff, kSolverTolerance);
  EXPECT_LT(sos.active_constraints, static_cast<int>(atoms.size()));
}

// The image polynomial against the planner-independent corrected pixel of
// constraint_atoms.h: constraint(w) = lambda c_z(w) (g(w) - required) with one
// constant lambda > 0 per atom; the depth polynomial is exactly the
// normalized slack times the weight.
TEST(SosPlannerTest, ConstraintPolynomialsMatchTheAtomsPointwise) {
  const PlanningScene scene = VisibilityScene();
  const PlanConstraints constraints = ImageMargin(5.0);
  SosCertificate sos;
  const Result<Plan> plan = PlanSos(scene, constraints, SosOptions(2), &sos);
  ASSERT_TRUE(plan.ok());
  const std::vector<ConstraintAtom> atoms = BuildConstraintAtoms(scene, constraints);
  for (const SosConstraintCertificate& c : sos.constraints) {
    const ConstraintAtom& atom = atoms[c.atom];
    const std::vector<ConstraintAtom> one{atom};
    std::vector<double> lhs, rhs;
    for (int i = 0; i <= 50; ++i) {
      const double w = i / 50.0;
      Eigen::VectorXd g;
      ASSERT_TRUE(EvaluateAtoms(*plan->path, scene, one, w, &g));
      const double depth_scaled = plan->path->ScaledPointInCamera(scene.points_initial[atom.index], w).z();
      lhs.push_back(c.constraint.Evaluate(w));
      rhs.push_back(atom.kind == ConstraintKind::kImage ? depth_scaled * (g(0) - atom.required)
                                                        : NormalizedSlack(atom, g(0)) * c.weight.Evaluate(w));
    }
    const Eigen::Map<const Eigen::VectorXd> a(lhs.data(), lhs.size()), b(rhs.data(), rhs.size());
    const double lambda = atom.kind == ConstraintKind::kImage ? a.dot(b) / b.dot(b) : 1.0;
    EXPECT_GT(lambda, 0.0);
    EXPECT_LT((a - lambda * b).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + a.cwiseAbs().maxCoeff())) << "atom " << c.atom;
  }
}

// The midpoint of the straight line 1 cm from an obstacle of 4 cm.
TEST(SosPlannerTest, AvoidsAnObstacleConservatively) {
  const PlanningScene scene = GentleScene();
  PlanConstraints constraints = ImageMargin(5.0);
  const Eigen::Vector3d center =
      0.5 * scene.t_initial_desired + 0.01 * scene.t_initial_desired.cross(Eigen::Vector3d::UnitZ()).normalized();
  constraints.obstacles.push_back({center, 0.04});
  const CameraPath line(scene.R_initial_desired, scene.t_initial_desired, 1, 1);
  const std::vector<ConstraintAtom> atoms = BuildConstraintAtoms(scene, constraints);
  ASSERT_FALSE(CertifyPath(line, scene, atoms).certified);
  SosCertificate sos;
  const Result<Plan> plan = PlanSos(scene, constraints, SosOptions(2), &sos);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->status, PlanStatus::kCertified) << plan->solver.status;
  ExpectValidSosCertificate(sos);
  EXPECT_GE(sos.rounds, 2);
  double closest = 1e300;
  for (int i = 0; i <= 10000; ++i) closest = std::min(closest, (plan->path->t_initial_camera(i / 1e4) - center).norm());
  EXPECT_GE(closest, 0.04);
  // The obstacle polynomial is a lower bound of the true clearance:
  // constraint / weight <= (|t - o|^2 - d^2) / (2 d^2).
  const SosConstraintCertificate& obstacle = sos.constraints.back();
  ASSERT_EQ(atoms[obstacle.atom].kind, ConstraintKind::kObstacle);
  for (int i = 0; i <= 100; ++i) {
    const double w = i / 100.0;
    const double d2 = 0.04 * 0.04;
    const double truth = ((plan->path->t_initial_camera(w) - center).squaredNorm() - d2) / (2.0 * d2);
    EXPECT_LE(obstacle.constraint.Evaluate(w) / obstacle.weight.Evaluate(w), truth + 1e-9);
  }
}

TEST(SosPlannerTest, FeasibleObjectiveStopsAtTheFirstCertifiedRound) {
  const PlanningScene scene = VisibilityScene();
  PlannerOptions options = SosOptions(2);
  options.objective = PlannerObjective::kFeasible;
  const Result<Plan> plan = PlanSos(scene, ImageMargin(5.0), options);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->status, PlanStatus::kCertified);
}

TEST(SosPlannerTest, HigherTranslationDegreesPlanToo) {
  const PlanningScene scene = VisibilityScene();
  for (int degree : {3, 4}) {
    SosCertificate sos;
    const Result<Plan> plan = PlanSos(scene, ImageMargin(5.0), SosOptions(degree), &sos);
    ASSERT_TRUE(plan.ok());
    EXPECT_EQ(plan->status, PlanStatus::kCertified) << degree << " " << plan->solver.status;
    ExpectValidSosCertificate(sos);
  }
}

TEST(SosPlannerTest, BearingOnlySceneHoldsTheTranslationAtZero) {
  PlanningScene scene = GentleScene();
  scene.t_initial_desired.setZero();
  for (Eigen::Vector3d& h : scene.points_initial) h.normalize();
  scene.bearing_only = true;
  scene.metric = false;
  scene.depth_scale = 1.0;
  const Result<Plan> plan = PlanSos(scene, ImageMargin(5.0), SosOptions(2));
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->status, PlanStatus::kCertified);
  for (double w : {0.0, 0.3, 0.7, 1.0}) EXPECT_EQ(plan->path->t_initial_camera(w).norm(), 0.0);
}

// ---------------------------------------------------------------------------
// Solver behaviour.

TEST(SosPlannerTest, PrintsNothingAndIsDeterministic) {
  const PlanningScene scene = VisibilityScene();
  testing::internal::CaptureStdout();
  const Result<Plan> first = PlanSos(scene, ImageMargin(5.0), SosOptions(2));
  const Result<Plan> second = PlanSos(scene, ImageMargin(5.0), SosOptions(2));
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ(first->path->translation_coefficients(), second->path->translation_coefficients());
  EXPECT_EQ(first->solver.iterations, second->solver.iterations);
}

TEST(SosPlannerTest, ConcurrentCallsAgree) {
  const PlanningScene scene = VisibilityScene();
  std::vector<std::vector<Eigen::Vector3d>> coefficients(4);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&, i] {
      const Result<Plan> plan = PlanSos(scene, ImageMargin(5.0), SosOptions(2));
      if (plan.ok()) coefficients[i] = plan->path->translation_coefficients();
    });
  }
  for (std::thread& t : threads) t.join();
  for (int i = 1; i < 4; ++i) EXPECT_EQ(coefficients[i], coefficients[0]);
  EXPECT_FALSE(coefficients[0].empty());
}

TEST(SosPlannerTest, TimeLimitStopsTheSolver) {
  const PlanningScene scene = VisibilityScene();
  PlannerOptions options = SosOptions(2);
  options.time_limit_ms = 1e-3;
  const Result<Plan> plan = PlanSos(scene, ImageMargin(5.0), options);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->status, PlanStatus::kTimeLimit);
  EXPECT_FALSE(plan->sos_min_gram_eigenvalue.has_value());
  EXPECT_TRUE(plan->path.has_value());  // the straight line
  EXPECT_LT(plan->planning_ms, 50.0);
}

// ---------------------------------------------------------------------------
// Error paths.

TEST(SosPlannerTest, RefusesBadOptions) {
  const PlanningScene scene = GentleScene();
  for (const auto& [rotation, translation] : {std::pair{2, 0}, std::pair{2, kMaxPathDegree + 1}, std::pair{0, 2}}) {
    PlannerOptions options = SosOptions(translation);
    options.rotation_degree = rotation;
    const Result<Plan> plan = PlanCameraMotion(scene, ImageMargin(5.0), options);
    ASSERT_FALSE(plan.ok());
    EXPECT_EQ(plan.error().code, ErrorCode::kInvalidPlannerOptions) << rotation << " " << translation;
  }
  for (double limit : {0.0, -1.0, std::nan("")}) {
    PlannerOptions options = SosOptions(2);
    options.time_limit_ms = limit;
    const Result<Plan> plan = PlanCameraMotion(scene, ImageMargin(5.0), options);
    ASSERT_FALSE(plan.ok());
    EXPECT_EQ(plan.error().code, ErrorCode::kInvalidPlannerOptions);
  }
}

TEST(SosPlannerTest, RefusesNonPinholeAndDeadZoneCameras) {
  const PlanningScene pinhole = GentleScene();
  for (const auto& [move, dead_zone] : {std::pair{0.8, 0.0}, std::pair{0.0, 20.0}}) {
    CameraIntrinsics k = Pinhole();
    k.xi = move;
    k.dead_zone_radius_px = dead_zone;
    PlanningScene scene = pinhole;
    scene.camera = UnifiedCamera(k);
    const Result<Plan> plan = PlanCameraMotion(scene, ImageMargin(5.0), SosOptions(2));
    ASSERT_FALSE(plan.ok());
    EXPECT_EQ(plan.error().code, ErrorCode::kMethodUnsupported) << move << " " << dead_zone;
    EXPECT_EQ(plan.error().field, "/planner/method");
  }
}

TEST(SosPlannerTest, RefusesObstaclesWithoutScale) {
  PlanningScene scene = GentleScene();
  scene.metric = false;
  PlanConstraints constraints = ImageMargin(5.0);
  constraints.obstacles.push_back({Eigen::Vector3d(0.1, 0.0, 0.0), 0.02});
  const Result<Plan> plan = PlanCameraMotion(scene, constraints, SosOptions(2));
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.error().code, ErrorCode::kScaleRequired);
  EXPECT_EQ(plan.error().field, "/constraints/obstacles");
}

}  // namespace
}  // namespace vsplan
