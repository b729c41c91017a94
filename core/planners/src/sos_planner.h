#pragma once
// The sum-of-squares planner (Chesi 2009 §3.2, (32)–(36)): the rotation held
// on the straight line in Euler parameters, the translation's free
// coefficients chosen by a semidefinite program (CSDP) that maximizes a
// common margin of every constraint polynomial, each proven nonnegative on
// [0, 1] by its Lukács form with positive semidefinite Gram matrices
// (sos_gram.h); obstacles by sequential convex restriction. How and why:
// docs/planners.md, "sos".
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
// The margin program maximizes m - kSosDeviationWeight sum_j |move_j| (move the
// free coefficients from the straight line, in those units): among paths of
// nearly the same margin it picks the one closest to the straight line
// instead of the interior-point method's centre of the optimal face. The
// margin given up is at most kSosDeviationWeight sum_j |move_j|, in practice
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
// Precondition: ValidatePlanningInput (plan_camera_motion.h) passed.
Result<Plan> PlanSos(const PlanningScene& scene, const PlanConstraints& constraints, const PlannerOptions& options,
                     SosCertificate* certificate = nullptr);

// method_unsupported (at /planner/method) unless the camera is a pinhole
// without a dead zone: the image constraints are polynomial in the
// translation only for a perspective projection.
std::optional<Error> SosApplicability(const PlanningScene& scene);

}  // namespace vsplan
