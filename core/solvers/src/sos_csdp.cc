#include "sos_csdp.h"

#include <csdp/declarations.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <utility>

#include "solver_lock.h"
#include "vsplan/core/base/result.h"

namespace vsplan::sos_internal {

namespace {

// The solve in progress, read by user_exit below. Written and read only while
// CsdpMutex() is held, so at most one solve is active.
struct ActiveSolve {
  std::chrono::steady_clock::time_point deadline;
  int iterations = 0;
};
ActiveSolve* active_solve = nullptr;

// CSDP's defaults (lib/initparams.c of CSDP 6.2.0), set here instead of by
// initparams(), which would read a param.csdp from the working directory.
paramstruc DefaultParameters() {
  paramstruc p;
  p.axtol = 1.0e-8;
  p.atytol = 1.0e-8;
  p.objtol = 1.0e-8;
  p.pinftol = 1.0e8;
  p.dinftol = 1.0e8;
  p.maxiter = 100;
  p.minstepfrac = 0.90;
  p.maxstepfrac = 0.97;
  p.minstepp = 1.0e-8;
  p.minstepd = 1.0e-8;
  p.usexzgap = 1;
  p.tweakgap = 0;
  p.affine = 0;
  p.perturbobj = 1;
  p.fastmode = 0;
  return p;
}

template <class T>
T* Allocate(size_t count) {
  // CSDP frees with free(): allocate with malloc, zeroed. An allocation
  // failure is fatal, as it is inside CSDP (exit code 205).
  void* memory = std::calloc(count, sizeof(T));
  VSPLAN_CHECK(memory != nullptr);
  return static_cast<T*>(memory);
}

// Entries of one symmetric block, merged: (row, col) -> value, row <= col.
using BlockEntries = std::map<std::pair<int, int>, double>;

// A_i's entries by block, in increasing block order, exact zeros dropped.
std::map<int, BlockEntries> EntriesByBlock(const std::vector<SdpEntry>& entries) {
  std::map<int, BlockEntries> by_block;
  for (const SdpEntry& e : entries) by_block[e.block][{e.row, e.col}] += e.value;
  for (auto& [block, values] : by_block) std::erase_if(values, [](const auto& kv) { return kv.second == 0.0; });
  std::erase_if(by_block, [](const auto& kv) { return kv.second.empty(); });
  return by_block;
}

bool IsFinite(const std::vector<SdpEntry>& entries) {
  return std::all_of(entries.begin(), entries.end(), [](const SdpEntry& e) { return std::isfinite(e.value); });
}

void CheckStructure(const SdpProblem& problem, const std::vector<SdpEntry>& entries) {
  for (const SdpEntry& e : entries) {
    VSPLAN_CHECK(e.block >= 0 && e.block < static_cast<int>(problem.blocks.size()));
    const SdpBlock& block = problem.blocks[e.block];
    VSPLAN_CHECK(0 <= e.row && e.row <= e.col && e.col < block.size);
    VSPLAN_CHECK(!block.diagonal || e.row == e.col);
  }
}

bool IsValid(const SdpProblem& problem) {
  VSPLAN_CHECK(!problem.objective.empty() && problem.objective.size() == problem.variable_matrices.size());
  for (const SdpBlock& block : problem.blocks) VSPLAN_CHECK(block.size >= 1);
  CheckStructure(problem, problem.constant);
  bool finite = IsFinite(problem.constant);
  for (const std::vector<SdpEntry>& matrix : problem.variable_matrices) {
    CheckStructure(problem, matrix);
    finite = finite && IsFinite(matrix);
  }
  for (double a : problem.objective) finite = finite && std::isfinite(a);
  return finite;
}

// C as CSDP's block matrix: dense column-major MATRIX blocks, 1-based DIAG
// vectors, both triangles filled (CSDP checks that C is symmetric).
blockmatrix MakeConstantMatrix(const SdpProblem& problem) {
  blockmatrix C;
  C.nblocks = static_cast<int>(problem.blocks.size());
  C.blocks = Allocate<blockrec>(C.nblocks + 1);
  for (int b = 0; b < C.nblocks; ++b) {
    blockrec& record = C.blocks[b + 1];
    record.blocksize = problem.blocks[b].size;
    record.blockcategory = problem.blocks[b].diagonal ? DIAG : MATRIX;
    if (problem.blocks[b].diagonal) {
      record.data.vec = Allocate<double>(record.blocksize + 1);
    } else {
      record.data.mat = Allocate<double>(static_cast<size_t>(record.blocksize) * record.blocksize);
    }
  }
  for (const SdpEntry& e : problem.constant) {
    blockrec& record = C.blocks[e.block + 1];
    const int n = record.blocksize;
    if (record.blockcategory == DIAG) {
      record.data.vec[e.row + 1] += e.value;
    } else {
      record.data.mat[e.col * n + e.row] += e.value;  // ijtok(row + 1, col + 1, n)
      if (e.row != e.col) record.data.mat[e.row * n + e.col] += e.value;
    }
  }
  return C;
}

sparseblock* MakeSparseBlock(int variable, int block, int block_size, const BlockEntries& values) {
  sparseblock* p = Allocate<sparseblock>(1);
  p->blocknum = block + 1;
  p->blocksize = block_size;
  p->constraintnum = variable + 1;
  p->numentries = static_cast<int>(values.size());
  p->entries = Allocate<double>(values.size() + 1);
  p->iindices = Allocate<int>(values.size() + 1);
  p->jindices = Allocate<int>(values.size() + 1);
  int j = 1;
  for (const auto& [index, value] : values) {
    p->iindices[j] = index.first + 1;
    p->jindices[j] = index.second + 1;
    p->entries[j] = value;
    ++j;
  }
  return p;
}

// The A_i as CSDP's linked lists, blocks in increasing order.
constraintmatrix* MakeConstraints(const SdpProblem& problem) {
  const int k = static_cast<int>(problem.variable_matrices.size());
  constraintmatrix* constraints = Allocate<constraintmatrix>(k + 1);
  for (int i = 0; i < k; ++i) {
    const std::map<int, BlockEntries> by_block = EntriesByBlock(problem.variable_matrices[i]);
    VSPLAN_CHECK(!by_block.empty());  // CSDP exits on an empty constraint
    sparseblock** tail = &constraints[i + 1].blocks;
    for (const auto& [block, values] : by_block) {
      *tail = MakeSparseBlock(i, block, problem.blocks[block].size, values);
      tail = &(*tail)->next;
    }
  }
  return constraints;
}

// The working storage and bookkeeping that easy_sdp() (lib/easysdp.c of CSDP
// 6.2.0) sets up around sdp(), reproduced so that sdp() can be called with
// printlevel 0 and explicit parameters; freed on destruction.
class SdpWorkspace {
 public:
  SdpWorkspace(int n, int k, blockmatrix C, constraintmatrix* constraints) : k_(k), C_(C), constraints_(constraints) {
    for (blockmatrix* m : {&work1, &work2, &work3, &Zi, &dZ, &dX}) alloc_mat(C, m);
    for (blockmatrix* m : {&bestx, &bestz, &cholxinv, &cholzinv}) alloc_mat_packed(C, m);
    const int long_size = std::max(n, k) + 1;
    for (double** v : {&workvec1, &workvec2, &workvec3, &workvec4, &workvec5, &workvec6, &workvec7, &workvec8, &diagO})
      *v = Allocate<double>(long_size);
    for (double** v : {&besty, &rhs, &dy, &dy1, &Fp}) *v = Allocate<double>(k + 1);
    const int ldam = (k % 2 == 0) ? k + 1 : k;
    O = Allocate<double>(static_cast<size_t>(ldam) * ldam);
    LinkConstraints();
    makefill(k, C, constraints, &fill, work1, 0);
    sort_entries(k, C, constraints);
  }
  ~SdpWorkspace() {
    for (blockmatrix m : {work1, work2, work3, Zi, dZ, dX}) free_mat(m);
    for (blockmatrix m : {bestx, bestz, cholxinv, cholzinv}) free_mat_packed(m);
    for (double* v : {workvec1, workvec2, workvec3, workvec4, workvec5, workvec6, workvec7, workvec8, diagO, besty, rhs,
                      dy, dy1, Fp, O})
      std::free(v);
    std::free(byblocks);
    for (sparseblock* p = fill.blocks; p != nullptr;) {
      sparseblock* next = p->next;
      std::free(p->entries);
      std::free(p->iindices);
      std::free(p->jindices);
      std::free(p);
      p = next;
    }
  }
  SdpWorkspace(const SdpWorkspace&) = delete;
  SdpWorkspace& operator=(const SdpWorkspace&) = delete;

  blockmatrix work1, work2, work3, bestx, bestz, Zi, dZ, dX, cholxinv, cholzinv;
  double *workvec1, *workvec2, *workvec3, *workvec4, *workvec5, *workvec6, *workvec7, *workvec8;
  double *diagO, *Fp, *O, *dy, *dy1, *rhs, *besty;
  sparseblock** byblocks = nullptr;
  constraintmatrix fill{nullptr};

 private:
  // issparse, the nextbyblock cross links and byblocks, as easy_sdp() does.
  void LinkConstraints() {
    for (int i = 1; i <= k_; ++i) {
      for (sparseblock* p = constraints_[i].blocks; p != nullptr; p = p->next) {
        const double entries = p->numentries;
        const double size = p->blocksize;
        const bool dense = 1.0 * k_ * k_ * entries * entries > 0.125 * k_ * size * size * size && p->numentries > 5;
        p->issparse = (dense && C_.blocks[p->blocknum].blockcategory != DIAG) ? 0 : 1;
        p->nextbyblock = nullptr;
      }
    }
    byblocks = Allocate<sparseblock*>(C_.nblocks + 1);
    std::vector<sparseblock*> last(C_.nblocks + 1, nullptr);
    for (int i = 1; i <= k_; ++i) {
      for (sparseblock* p = constraints_[i].blocks; p != nullptr; p = p->next) {
        if (last[p->blocknum] == nullptr) {
          byblocks[p->blocknum] = p;
        } else {
          last[p->blocknum]->nextbyblock = p;
        }
        last[p->blocknum] = p;
      }
    }
  }

  int k_;
  blockmatrix C_;
  constraintmatrix* constraints_;
};

int TotalSize(const SdpProblem& problem) {
  int n = 0;
  for (const SdpBlock& block : problem.blocks) n += block.size;
  return n;
}

// Holds the lock, allocates CSDP's problem, runs sdp() and frees everything.
SdpSolution RunCsdp(const SdpProblem& problem, std::chrono::steady_clock::time_point deadline) {
  const int n = TotalSize(problem);
  const int k = static_cast<int>(problem.objective.size());
  std::lock_guard<std::mutex> lock(CsdpMutex());
  blockmatrix C = MakeConstantMatrix(problem);
  double* a = Allocate<double>(k + 1);
  for (int i = 0; i < k; ++i) a[i + 1] = problem.objective[i];
  constraintmatrix* constraints = MakeConstraints(problem);
  blockmatrix X, Z;
  double* y = nullptr;
  initsoln(n, k, C, a, constraints, &X, &y, &Z);
  SdpSolution solution;
  ActiveSolve solve{deadline, 0};
  active_solve = &solve;
  {
    SdpWorkspace w(n, k, C, constraints);
    checkc(n, C, 0);
    checkconstraints(n, k, C, constraints, 0);
    solution.return_code =
        sdp(n, k, C, a, 0.0, constraints, w.byblocks, w.fill, X, y, Z, w.cholxinv, w.cholzinv,
            &solution.primal_objective, &solution.dual_objective, w.work1, w.work2, w.work3, w.workvec1, w.workvec2,
            w.workvec3, w.workvec4, w.workvec5, w.workvec6, w.workvec7, w.workvec8, w.diagO, w.bestx, w.besty, w.bestz,
            w.Zi, w.O, w.rhs, w.dZ, w.dX, w.dy, w.dy1, w.Fp, 0, DefaultParameters());
  }
  active_solve = nullptr;
  solution.iterations = solve.iterations;
  solution.y = Eigen::Map<const Eigen::VectorXd>(y + 1, k);
  free_prob(n, k, C, a, constraints, X, y, Z);
  return solution;
}

}  // namespace

std::string CsdpReturnCodeName(int return_code) {
  switch (return_code) {
    case kCsdpSolved:
      return "solved";
    case 1:
      return "primal_infeasible";
    case 2:
      return "dual_infeasible";
    case kCsdpSolvedReducedAccuracy:
      return "solved_reduced_accuracy";
    case 4:
      return "max_iterations";
    case 5:
      return "stuck_primal_feasibility";
    case 6:
      return "stuck_dual_feasibility";
    case 7:
      return "lack_of_progress";
    case 8:
      return "singular";
    case 9:
      return "nan_or_inf";
    case kCsdpStoppedByUser:
      return "stopped";
    case kCsdpInvalidProblem:
      return "invalid_problem";
    default:
      return "unknown";
  }
}

SdpSolution SolveWithCsdp(const SdpProblem& problem, std::chrono::steady_clock::time_point deadline) {
  if (!IsValid(problem)) return SdpSolution{};
  return RunCsdp(problem, deadline);
}

}  // namespace vsplan::sos_internal

// CSDP's user exit (csdpuser.pdf, "The User Exit Routine"): CSDP calls it at
// the start of every iteration and stops (return code 10) when it returns 1.
// The library's default returns 0; linking this definition replaces it, as
// the manual describes. It counts iterations and enforces the deadline of the
// solve in progress; outside SolveWithCsdp it behaves like the default.
extern "C" int user_exit(int, int, struct blockmatrix, double*, double, double, double, struct constraintmatrix*,
                         struct blockmatrix, double*, struct blockmatrix, struct paramstruc) {
  using vsplan::sos_internal::active_solve;
  if (active_solve == nullptr) return 0;
  ++active_solve->iterations;
  return std::chrono::steady_clock::now() > active_solve->deadline ? 1 : 0;
}
