#pragma once
// A thin, silent, exit-safe wrapper around CSDP 6.2.0 (Borchers, "CSDP, a C
// library for semidefinite programming", Optim. Methods Softw. 11 (1999);
// docs/dependencies.md §3.2), internal to the SOS planner.
//
// CSDP solves the primal–dual pair
//   (P)  max tr(C X)   s.t. tr(A_i X) = a_i (i = 1..k),  X >= 0,
//   (D)  min a^T y     s.t. Z = sum_i y_i A_i - C,        Z >= 0,
// with X, Z, C, A_i symmetric and block diagonal. The SOS planner uses the
// dual side: y are the decision variables and Z the Gram matrices.
//
// Indices here are 0-based; the wrapper builds CSDP's 1-based arrays. It
// validates the problem before calling CSDP (which calls exit() on malformed
// input), calls the low-level sdp() with printlevel 0 and fixed parameters
// (no param.csdp is read, nothing is printed), holds CsdpMutex() (CSDP keeps
// static work arrays) and frees every allocation.

#include <Eigen/Core>
#include <chrono>
#include <string>
#include <vector>

namespace vsplan::sos_internal {

struct SdpBlock {
  int size = 1;           // >= 1
  bool diagonal = false;  // a diagonal (LP) block: only entries with row == col
};

// One entry of a symmetric block matrix: the value sits at (row, col) and
// (col, row) of block `block`. Precondition: row <= col.
struct SdpEntry {
  int block = 0;
  int row = 0;
  int col = 0;
  double value = 0.0;
};

struct SdpProblem {
  std::vector<SdpBlock> blocks;
  std::vector<double> objective;                         // a: one per variable y_i
  std::vector<SdpEntry> constant;                        // C; repeated entries add up
  std::vector<std::vector<SdpEntry>> variable_matrices;  // A_i, one per variable; repeated entries add up
};

// CSDP's return codes (csdpuser.pdf, table "Return codes"), plus the wrapper's.
inline constexpr int kCsdpSolved = 0;
inline constexpr int kCsdpSolvedReducedAccuracy = 3;
inline constexpr int kCsdpStoppedByUser = 10;   // user_exit returned 1: the deadline passed
inline constexpr int kCsdpInvalidProblem = -1;  // not sent to CSDP: a non-finite value

// "solved", "primal_infeasible", ..., "stopped", "invalid_problem".
std::string CsdpReturnCodeName(int return_code);

struct SdpSolution {
  int return_code = kCsdpInvalidProblem;
  int iterations = 0;  // interior-point iterations (calls of user_exit)
  Eigen::VectorXd y;   // the dual variables; empty unless CSDP ran
  double primal_objective = 0.0;
  double dual_objective = 0.0;
};

// Solves the problem with CSDP, stopping at the first iteration that starts
// after `deadline` (return code kCsdpStoppedByUser). Preconditions (checked,
// programmer errors): at least one variable, every A_i has a nonzero entry,
// indices in range with row <= col, diagonal blocks only on the diagonal.
// Non-finite values give kCsdpInvalidProblem without calling CSDP.
// Thread-safe (serialized on CsdpMutex()); deterministic.
SdpSolution SolveWithCsdp(const SdpProblem& problem, std::chrono::steady_clock::time_point deadline);

}  // namespace vsplan::sos_internal
