#pragma once
// The scaled semidefinite program that src/identification/sdp.cpp hands to a solver, and the two
// back ends (sdp_sdpa.cpp, sdp_dsdp.cpp; each in its own file because SDPA's headers bring
// `using namespace std` and unprefixed macros).
//
//   minimise y[variables - 1]   subject to   G_l(y) = sum over entries >= 0   for every block l
//
// y = (z, u): the scaled parameters and the epigraph variable u >= ||U z - b|| of the objective. A block's data
// are the upper-triangle entries (row <= col) of its constant (var = -1) and of the matrix that
// multiplies y[var]; every (var, row, col) appears at most once, and every y[i] appears in some
// entry (SDPA stops on an empty data matrix).

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace loopdyn::sdp_detail {

struct Entry {
  int var = -1;  // -1: the constant
  int row = 0;   // row <= col, 0-based
  int col = 0;
  double value = 0;
};

struct ConeBlock {
  int size = 0;
  std::vector<Entry> entries;
};

struct ScaledSdp {
  int variables = 0;           // y = (z, u), u last
  std::vector<ConeBlock> sdp;  // sdp[0]: the objective block
  std::vector<ConeBlock> lp;   // 1 x 1 blocks: linear inequalities (entries at row = col = 0)
  Eigen::VectorXd start;       // initial y (empty: none; DSDP only)
  double tolerance = 1e-9;
  int max_iterations = 200;
};

enum class Verdict {
  Optimal,     // the solver certifies optimality to the tolerance
  Infeasible,  // the solver certifies that the blocks have no common point
  Unfinished   // anything else (iteration limit, numerical trouble): the caller checks the point
};

struct BackendResult {
  Eigen::VectorXd y;                      // variables
  std::vector<Eigen::MatrixXd> sdp_dual;  // the multiplier of every sdp block (full symmetric)
  Eigen::VectorXd lp_dual;                // the multiplier of every lp row
  Verdict verdict = Verdict::Unfinished;
  std::string status;  // "SDPA: pdOPT (optimal) after 21 iterations, relative gap 1e-10"
  int iterations = 0;
};

BackendResult solve_with_sdpa(const ScaledSdp& problem);
BackendResult solve_with_dsdp(const ScaledSdp& problem);

}  // namespace loopdyn::sdp_detail
