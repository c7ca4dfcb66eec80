// The DSDP 5.8 back end of solve_lmi_least_squares (sdp_backends.hpp).
//
// DSDP's form: maximise b^T y subject to C - sum_i y_i A_i >= 0 (its "dual", our problem:
// C = constant, A_i = -coefficient, b = -e_u), with the primal matrix X >= 0 (our multipliers).
// SDP data are given per (block, variable) in DSDP's packed lower-triangular numbering
// (entry (i, j), i >= j, at i (i + 1) / 2 + j); the 1 x 1 blocks form one LP cone (c - A^T y >= 0,
// column-sparse over the variables, column 0 = c). DSDP keeps pointers to the arrays until it is
// destroyed. It prints only through its monitors (not set) and on API errors (their codes are
// turned into NumericalError here).

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <dsdp/dsdp5.h>
#include <fmt/format.h>

#include "loopdyn/model/errors.hpp"
#include "sdp_backends.hpp"

namespace loopdyn::sdp_detail {

namespace {

void check(int info, const char* call) {
  if (info != 0) throw NumericalError(fmt::format("solve_lmi_least_squares: DSDP: {} failed (code {})", call, info));
}

struct DsdpDeleter {
  void operator()(DSDP_C* d) const { DSDPDestroy(d); }
};

std::string reason_words(DSDPTerminationReason reason) {
  switch (reason) {
    case DSDP_CONVERGED: return "converged";
    case DSDP_INFEASIBLE_START: return "infeasible start";
    case DSDP_SMALL_STEPS: return "stopped: short steps (numerical difficulties)";
    case DSDP_INDEFINITE_SCHUR_MATRIX: return "stopped: indefinite Schur matrix";
    case DSDP_MAX_IT: return "stopped: iteration limit";
    case DSDP_NUMERICAL_ERROR: return "stopped: numerical error";
    case DSDP_UPPERBOUND: return "stopped: objective bound reached";
    case DSDP_USER_TERMINATION: return "stopped by the monitor";
    case CONTINUE_ITERATING: return "not finished";
  }
  return "unknown termination";
}

std::string solution_words(DSDPSolutionType type) {
  switch (type) {
    case DSDP_PDFEASIBLE: return "primal and dual feasible";
    case DSDP_UNBOUNDED: return "dual unbounded, primal infeasible";
    case DSDP_INFEASIBLE: return "dual infeasible (our constraints have no common point)";
    case DSDP_PDUNKNOWN: return "feasibility unknown";
  }
  return "unknown solution type";
}

/// Packed lower-triangular index of (row, col) with row <= col, i.e. of (col, row) in the lower triangle.
int packed(int row, int col) { return col * (col + 1) / 2 + row; }

}  // namespace

BackendResult solve_with_dsdp(const ScaledSdp& p) {
  // One DSDP solve at a time: DSDP keeps file-scope state (its event log and log settings).
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  const int m = p.variables;
  // The data arrays, declared before the solver so that they outlive it (DSDP keeps pointers).
  std::vector<std::vector<int>> index;
  std::vector<std::vector<double>> value;
  std::vector<int> lp_start, lp_row;
  std::vector<double> lp_value;
  DSDP raw = nullptr;
  check(DSDPCreate(m, &raw), "DSDPCreate");
  const std::unique_ptr<DSDP_C, DsdpDeleter> dsdp(raw);
  check(DSDPSetDualObjective(raw, m, -1.0), "DSDPSetDualObjective");  // maximise -u (variables from 1)

  // The SDP blocks: per block and variable (0: the constant) one sparse packed vector.
  const int nsdp = static_cast<int>(p.sdp.size());
  SDPCone cone = nullptr;
  check(DSDPCreateSDPCone(raw, nsdp, &cone), "DSDPCreateSDPCone");
  std::vector<std::pair<int, int>> owner;  // (block, DSDP variable) of each array
  for (int l = 0; l < nsdp; ++l) {
    const ConeBlock& blk = p.sdp[static_cast<size_t>(l)];
    check(SDPConeSetBlockSize(cone, l, blk.size), "SDPConeSetBlockSize");
    std::vector<std::vector<int>> bi(static_cast<size_t>(m) + 1);
    std::vector<std::vector<double>> bv(static_cast<size_t>(m) + 1);
    for (const Entry& e : blk.entries) {
      const auto v = static_cast<size_t>(e.var + 1);
      bi[v].push_back(packed(e.row, e.col));
      bv[v].push_back(e.var < 0 ? e.value : -e.value);
    }
    for (int v = 0; v <= m; ++v)
      if (!bi[static_cast<size_t>(v)].empty()) {
        index.push_back(std::move(bi[static_cast<size_t>(v)]));
        value.push_back(std::move(bv[static_cast<size_t>(v)]));
        owner.emplace_back(l, v);
      }
  }
  for (size_t a = 0; a < index.size(); ++a) {
    check(
        SDPConeSetASparseVecMat(cone, owner[a].first, owner[a].second, p.sdp[static_cast<size_t>(owner[a].first)].size,
                                1.0, 0, index[a].data(), value[a].data(), static_cast<int>(index[a].size())),
        "SDPConeSetASparseVecMat");
  }

  // The LP cone: c - A^T y >= 0 with column 0 = c and column i = A's row for y_i.
  LPCone lp = nullptr;
  const int nlp = static_cast<int>(p.lp.size());
  if (nlp > 0) {
    check(DSDPCreateLPCone(raw, &lp), "DSDPCreateLPCone");
    std::vector<std::vector<std::pair<int, double>>> column(static_cast<size_t>(m) + 1);
    for (int row = 0; row < nlp; ++row)
      for (const Entry& e : p.lp[static_cast<size_t>(row)].entries)
        column[static_cast<size_t>(e.var + 1)].emplace_back(row, e.var < 0 ? e.value : -e.value);
    lp_start.push_back(0);
    for (const auto& col : column) {  // rows ascending within a column: pushed in row order
      for (const auto& [row, v] : col) {
        lp_row.push_back(row);
        lp_value.push_back(v);
      }
      lp_start.push_back(static_cast<int>(lp_row.size()));
    }
    check(LPConeSetData(lp, nlp, lp_start.data(), lp_row.data(), lp_value.data()), "LPConeSetData");
  }

  // DSDP's gap criterion at tolerance / 100: with it DSDP's x is as accurate as SDPA's, which
  // stops near tolerance / 10 (sdp_sdpa.cpp); at the tolerance itself DSDP's points on a curved
  // boundary are off by about 3e-7 (relative) for tolerance 1e-9 (tests/identification/sdp_test.cpp).
  check(DSDPSetGapTolerance(raw, p.tolerance / 100), "DSDPSetGapTolerance");
  check(DSDPSetMaxIts(raw, p.max_iterations), "DSDPSetMaxIts");
  if (p.start.size() == m)
    for (int i = 0; i < m; ++i) check(DSDPSetY0(raw, i + 1, p.start(i)), "DSDPSetY0");
  check(DSDPSetup(raw), "DSDPSetup");
  check(DSDPSolve(raw), "DSDPSolve");

  BackendResult out;
  DSDPTerminationReason reason = CONTINUE_ITERATING;
  DSDPSolutionType type = DSDP_PDUNKNOWN;
  check(DSDPStopReason(raw, &reason), "DSDPStopReason");
  check(DSDPGetSolutionType(raw, &type), "DSDPGetSolutionType");
  check(DSDPGetIts(raw, &out.iterations), "DSDPGetIts");
  out.y.resize(m);
  check(DSDPGetY(raw, out.y.data(), m), "DSDPGetY");
  double primal = 0, dual = 0;
  check(DSDPGetPPObjective(raw, &primal), "DSDPGetPPObjective");
  check(DSDPGetDDObjective(raw, &dual), "DSDPGetDDObjective");

  double infeasibility = 0;  // DSDP's r: it solves C - A^T y + r I >= 0 with r penalised
  check(DSDPGetR(raw, &infeasibility), "DSDPGetR");
  // Infeasible: DSDP's verdict, or a converged run that needed r > 0 (the blocks, of size O(1)
  // after scaling, are then violated by about r; DSDP still calls such a run feasible).
  if (type == DSDP_INFEASIBLE || (reason == DSDP_CONVERGED && infeasibility > 1e-6)) out.verdict = Verdict::Infeasible;
  else if (reason == DSDP_CONVERGED && type == DSDP_PDFEASIBLE) out.verdict = Verdict::Optimal;
  const double gap = std::abs(primal - dual) / std::max(1.0, 0.5 * (std::abs(primal) + std::abs(dual)));
  out.status = fmt::format("DSDP: {}, {}, after {} iterations, relative gap {:.2g}, r {:.2g}", reason_words(reason),
                           solution_words(type), out.iterations, gap, infeasibility);

  // The multipliers: DSDP's X, packed lower triangular per block; the LP cone's x.
  out.lp_dual = Eigen::VectorXd::Zero(nlp);
  for (const ConeBlock& blk : p.sdp) out.sdp_dual.push_back(Eigen::MatrixXd::Zero(blk.size, blk.size));
  if (out.verdict != Verdict::Infeasible && DSDPComputeX(raw) == 0) {
    for (int l = 0; l < nsdp; ++l) {
      double* X = nullptr;
      int nn = 0;
      check(SDPConeGetXArray(cone, l, &X, &nn), "SDPConeGetXArray");
      Eigen::MatrixXd& Y = out.sdp_dual[static_cast<size_t>(l)];
      for (int i = 0; i < Y.rows(); ++i)
        for (int j = 0; j <= i; ++j) Y(i, j) = Y(j, i) = X[i * (i + 1) / 2 + j];
    }
    if (nlp > 0) {
      double* x = nullptr;
      int nn = 0;
      check(LPConeGetXArray(lp, &x, &nn), "LPConeGetXArray");
      out.lp_dual = Eigen::Map<const Eigen::VectorXd>(x, nlp);
    }
  }
  return out;
}

}  // namespace loopdyn::sdp_detail
