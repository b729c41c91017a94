#pragma once
// The sum-of-squares planner (Chesi 2009 §3.2, (32)–(36)).
//
// Path. The rotation is fixed to the straight line in the Euler-parameter
// domain, r(w) = (1 - w) r0 + w r1 (Chesi (23), (26) with gamma = 1), whatever
// options.rotation_degree says; the translation has degree tau =
// options.translation_degree and its free coefficients t_1 .. t_{tau-1}
// (Chesi (25), CameraPath::FromFreeCoefficients) are the decision variables.
// Then c(w) = E(r(w))^T (h - t(w)) (Chesi (29)) is affine in them, and so is
// every constraint polynomial below. A pure rotation (scene.bearing_only)
// holds the translation at zero: there is nothing to decide, and the program
// only certifies the straight rotation.
//
// Constraints, one polynomial h(w) per atom of BuildConstraintAtoms (same
// order), each required to be >= 0 on [0, 1]:
//   image      the corrected trajectory of Chesi (28), (30) for a pinhole:
//              u(w) = (fx c_x + skew c_y) / c_z + cx + (1 - w) a_u + w b_u
//              (a, b the scene's pixel corrections), so, for the left side,
//              h = fx c_x + skew c_y + (cx + (1 - w) a_u + w b_u - margin) c_z,
//              and likewise for the other sides (Chesi (32)); with c_z > 0
//              (the depth atom) h >= 0 is exactly u >= margin;
//   depth      h = c_z - min_depth |r|^2 (Shen–Chesi (29), (33));
//   workspace  h = n^T t(w) - offset (Chesi (31));
//   obstacle   |t - o|^2 - d^2 is not affine (nor concave) in t; it is
//              replaced by its lower bound from the convexity of |.|^2 at a
//              reference path t_ref(w),
//                |t - o|^2 >= 2 (t_ref - o)^T (t - o) - |t_ref - o|^2
//                          = |t - o|^2 - |t - t_ref|^2,
//              which is affine in t, so h = 2 (t_ref - o)^T (t - o) -
//              |t_ref - o|^2 - d^2 >= 0 implies the true constraint
//              (conservative). The program is solved in rounds (sequential
//              convex programming): t_ref is the straight line first, then
//              the previous round's path. The bound is exact at t = t_ref, so
//              the previous path is feasible for the next round with the same
//              margin: the margin never decreases. At w = 0 and 1 the path
//              equals every t_ref, so the ends impose exactly the true
//              constraint there (satisfied when the ends are outside the
//              obstacles, which no path can change).
// A common margin m is maximized (Chesi (36) as an optimization): every
// h - m n_h must be nonnegative on [0, 1], with a fixed weight n_h > 0 that
// makes m comparable to the normalized slacks of constraint_atoms.h:
//   image      n = reference_px D_i |r|^2, D_i the smaller depth of feature i
//              at the two ends: h / n = (depth(w) / D_i) (u - bound) /
//              reference_px, a weighting, not exactly pixels;
//   depth      n = depth_scale |r|^2: h / n is exactly the normalized slack;
//   workspace  n = reference: exactly the normalized slack;
//   obstacle   n = 2 d^2: (|t - o|^2 - d^2) / (2 d^2) ~ (|t - o| - d) / d.
// m is capped at kSosMarginCap, and each free coefficient may move at most
// kSosTranslationBound times max(|t_initial_desired|, depth_scale) per
// coordinate from the straight line, so that the program is bounded; a small
// penalty on that move (kSosDeviationWeight) breaks ties. The plan's
// certificate is computed independently afterwards (CertifyPath), and decides
// its status.
//
// Nonnegativity on [0, 1]. A univariate polynomial of degree <= d is >= 0 on
// [0, 1] if and only if it has the Lukács form of sos_gram.h with positive
// semidefinite Gram matrices (Chesi (34)–(36) with the multiplier w (1 - w)
// chosen so that the form is exact). So for a fixed rotation the SOS step
// adds no conservatism: without obstacles the program finds the path of the
// parametrized family with the largest margin (up to the solver's tolerance
// and the bounds); only the obstacle bound is conservative.
//
// The margin program (CSDP, dual form: min a^T y s.t. sum_i y_i A_i - C = Z
// >= 0): y = (the free translation coefficients, scaled by
// max(|t_initial_desired|, depth_scale); m; the SMR parameters alpha of every
// identity, Chesi (7)); Z = the Gram pair P(h - m n) + L(alpha) of each
// identity (Chesi (7)–(8), sos_gram.h), affine in y, so the coefficient
// identities hold by construction, plus one diagonal block with the bounds.
// Each identity is divided by the largest coefficient of its weight, so that
// its Gram entries are O(1). For 9 points and tau = 2: image identities of
// degree 5 (two 3x3 Gram blocks, 6 alphas), depth of degree 4 (3x3 and 2x2,
// 4 alphas), obstacles of degree 4, workspace of degree 2.
//
// Constraint generation. CSDP factors a dense Schur complement of the size of
// y, so the program is solved on an active set of identities: first those
// whose exact margin (min_w h / n, MinimumOfRatio of interval_minimum.h) at the
// reference path is within kSosActiveSetBand of the smallest; after each
// solve the kSosActiveSetJoin identities that its path breaks most (by more
// than kSosActiveSetTolerance) join, until none is broken. The active-set
// program is a relaxation, so its margin bounds the full program's from
// above; a solution that breaks nothing solves the full program.
//
// The certificate. For the returned path every constraint polynomial is
// rebuilt from the CameraPath itself, and for each atom one small program
// (max t s.t. G - t I >= 0 with G = P(h - m n) + L(alpha)) finds Gram
// matrices of h - m n, with m the path's exact weighted margin minus
// kSosCertificateBackoff so that every identity is strictly feasible.
// sos_min_gram_eigenvalue is the smallest eigenvalue of all of them (Eigen),
// sos_max_residual the largest coefficient mismatch of the identities,
// recomputed in double from the Gram matrices.
//
// Thread-safety: CSDP is not thread-safe; every solve holds CsdpMutex()
// (solver_lock.h), so concurrent calls are safe but serialized. CSDP prints
// nothing and never sees malformed input. Deterministic.

#include <Eigen/Core>
#include <vector>

#include "sos_gram.h"
#include "vsplan/core/base/result.h"
#include "vsplan/core/path/polynomial.h"
#include "vsplan/core/planners/plan.h"
#include "vsplan/core/scene/plan_constraints.h"
#include "vsplan/core/scene/planning_scene.h"

namespace vsplan {

// The upper bound on the common margin m (a normalized slack: 1 is e.g. half
// the smaller image side, or one depth_scale).
inline constexpr double kSosMarginCap = 1.0;
// |t_i - t_i(straight line)| per coordinate, in units of
// max(|t_initial_desired|, depth_scale): 4 lets a degree-2 path leave the
// straight line by up to one such unit at w = 1/2.
inline constexpr double kSosTranslationBound = 4.0;
// The margin program maximizes m - kSosDeviationWeight sum_j |xi_j| (xi the
// free coefficients from the straight line, in those units): among paths of
// nearly the same margin it picks the one closest to the straight line
// instead of the interior-point method's centre of the optimal face. The
// margin given up is at most kSosDeviationWeight sum_j |xi_j|, in practice
// ~1e-3.
inline constexpr double kSosDeviationWeight = 1e-3;
// Obstacle linearization rounds: at most this many programs, fewer when the
// margin improves by less than kSosRoundTolerance.
inline constexpr int kSosMaxRounds = 6;
inline constexpr double kSosRoundTolerance = 1e-4;
// Constraint generation: the first program holds the constraints whose exact
// margin at the reference path is within kSosActiveSetBand of the smallest;
// the kSosActiveSetJoin constraints that the solution breaks most (by more
// than kSosActiveSetTolerance, normalized margin) join after each program.
inline constexpr double kSosActiveSetBand = 0.2;
inline constexpr int kSosActiveSetJoin = 4;
inline constexpr double kSosActiveSetTolerance = 1e-7;
// The certificate proves h >= (margin - kSosCertificateBackoff) n, so that
// every identity is strictly feasible and its Gram matrices definite.
inline constexpr double kSosCertificateBackoff = 1e-6;

// The certificate of one atom on the returned path:
//   constraint - margin * weight = LukacsPolynomial(degree, gram_0, gram_1)
// (sos_gram.h), both sides divided by the atom's fixed scale (see above), up
// to `residual`.
struct SosConstraintCertificate {
  int atom = 0;           // index into BuildConstraintAtoms(scene, constraints)
  int degree = 0;         // the degree bound d of the identity
  Polynomial constraint;  // h / scale, rebuilt from the returned CameraPath
  Polynomial weight;      // n / scale, > 0 on [0, 1]
  Eigen::MatrixXd gram_0;
  Eigen::MatrixXd gram_1;
  double min_eigenvalue = 0.0;  // the smallest eigenvalue of G0 and G1 (Eigen)
  // max over coefficients of |LukacsPolynomial - (constraint - margin weight)|.
  double residual = 0.0;
};

struct SosCertificate {
  // The proven margin: constraint >= margin * weight on [0, 1] for every
  // atom, with the Gram matrices below as the proof. It is the path's exact
  // weighted margin (min over atoms of min_w constraint / weight) minus
  // kSosCertificateBackoff.
  double margin = 0.0;
  // The optimum m that CSDP reached on the returned path's program (its
  // final active set): equal to the exact margin up to the solver's
  // tolerance, since the Lukács form is exact.
  double program_margin = 0.0;
  std::vector<SosConstraintCertificate> constraints;  // one per atom, atom order
  double min_gram_eigenvalue = 0.0;                   // over every Gram matrix
  double max_residual = 0.0;                          // over every identity
  int rounds = 0;                                     // obstacle linearization rounds
  int active_constraints = 0;                         // atoms in the returned program
};

// Plans with the programs above. The Plan has method kSos, the path found
// (rotation degree 1), its independent certificate CertifyPath(path, scene,
// BuildConstraintAtoms(scene, constraints)), and status
//   kCertified    that certificate holds and the SOS certificate is complete;
//   kSolverFailed the first margin program failed (solver.status has CSDP's
//                 return code; a later round's failure keeps the best path);
//   kTimeLimit    options.time_limit_ms ran out (checked at every CSDP
//                 iteration) before a certified path and its SOS certificate
//                 were complete: the best path so far, or the straight line;
//   kInfeasible   otherwise (the best path breaks certificate.binding);
// solver {"csdp", "<name> (<code>)" of the last margin program, CSDP
// iterations summed over every program, the number of programs};
// sos_min_gram_eigenvalue and sos_max_residual of the SOS certificate, also
// returned whole in `certificate` when given (both unset when it is not
// complete). Objective kFeasible stops at the first certified round.
// Errors: ValidatePlanConstraints' errors; kMethodUnsupported for a camera
// other than a pinhole (xi != 0: the image constraints are not polynomial in
// the translation) or with a dead zone; kInvalidPlannerOptions for a degree
// outside 1..kMaxPathDegree or a time limit that is not a positive number.
// method_unsupported (at /planner/method) unless the camera is a pinhole
// without a dead zone: the image constraints are polynomial in the
// translation only for a perspective projection.
std::optional<Error> SosApplicability(const PlanningScene& scene);

// Precondition: ValidatePlanningInput (plan_camera_motion.h) passed.
Result<Plan> PlanSos(const PlanningScene& scene, const PlanConstraints& constraints, const PlannerOptions& options,
                     SosCertificate* certificate = nullptr);

}  // namespace vsplan
