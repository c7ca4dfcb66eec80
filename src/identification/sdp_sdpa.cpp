// The SDPA 7.3 back end of solve_lmi_least_squares (sdp_backends.hpp).
//
// SDPA's form: minimise c^T y subject to X = sum_i F_i y_i - F_0 >= 0 (its "primal", our
// problem: F_0 = -constant, c = kappa e_u), with the dual matrix Y >= 0 (our multipliers). The
// 1 x 1 blocks go into one LP block. SDPA calls exit() on malformed input (an index out of
// range, the same entry twice): the data built by sdp.cpp are well formed by construction.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <mutex>
#include <sstream>
#include <streambuf>

#include <fmt/format.h>
#include <sdpa_call.h>

#include "sdp_backends.hpp"

namespace loopdyn::sdp_detail {

namespace {

/// Replaces std::cout's buffer while it lives: SDPA writes diagnostics to std::cout (its rMessage
/// macro) whatever its display setting.
class CoutCapture {
 public:
  CoutCapture() : previous_(std::cout.rdbuf(text_.rdbuf())) {}
  ~CoutCapture() { std::cout.rdbuf(previous_); }
  CoutCapture(const CoutCapture&) = delete;
  CoutCapture& operator=(const CoutCapture&) = delete;
  std::string text() const { return text_.str(); }

 private:
  std::ostringstream text_;
  std::streambuf* previous_;
};

/// SDPA's phase in words, and what it means for our problem (SDPA's primal).
std::string phase_words(SDPA::PhaseType phase) {
  switch (phase) {
    case SDPA::noINFO: return "noINFO (no verdict)";
    case SDPA::pFEAS: return "pFEAS (feasible point, optimality not reached)";
    case SDPA::dFEAS: return "dFEAS (only the dual is feasible)";
    case SDPA::pdFEAS: return "pdFEAS (primal and dual feasible, gap not closed)";
    case SDPA::pdINF: return "pdINF (primal and dual infeasible)";
    case SDPA::pFEAS_dINF: return "pFEAS_dINF (dual infeasible)";
    case SDPA::pINF_dFEAS: return "pINF_dFEAS (primal infeasible)";
    case SDPA::pdOPT: return "pdOPT (optimal)";
    case SDPA::pUNBD: return "pUNBD (primal unbounded: as ||R x - r|| >= 0, the constraints are infeasible)";
    case SDPA::dUNBD: return "dUNBD (dual unbounded: primal infeasible)";
  }
  return "unknown phase";
}

Verdict verdict_of(SDPA::PhaseType phase) {
  switch (phase) {
    case SDPA::pdOPT: return Verdict::Optimal;
    case SDPA::pINF_dFEAS:
    case SDPA::dUNBD:
    case SDPA::pdINF:
    case SDPA::pUNBD: return Verdict::Infeasible;
    default: return Verdict::Unfinished;
  }
}

/// The last line SDPA wrote, shortened (its messages end in " :: line N in FILE").
std::string last_message(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  if (const auto at = last.find(" :: line "); at != std::string::npos) last.erase(at);
  return last;
}

}  // namespace

BackendResult solve_with_sdpa(const ScaledSdp& p) {
  // One SDPA solve at a time: std::cout is swapped (above), and SDPA's MUMPS interface keeps
  // static state.
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  const CoutCapture capture;

  // SDPA 7.3 stops ("Strange behavior : primal < dual") once the absolute duality gap is below
  // 1e-6 (with both objectives above 1e-4 in size), whatever epsilonStar asks. The objective is
  // therefore multiplied by kappa = 1e-5 / tolerance, so that this happens at a gap of
  // tolerance / 10 in u, and the blocks by gamma = sqrt(kappa), so that the primal matrices
  // (~ gamma) and the dual ones (~ kappa / gamma) stay of one size for SDPA's initial point
  // lambda I (lambda = max(100, gamma)). The solution y is unchanged; the duals are Y gamma / kappa.
  // SDPA's feasibility errors are absolute: of the primal matrices (~gamma) and of the dual
  // equations (~kappa); epsilonDash = tolerance * gamma.
  const double kappa = std::clamp(1e-5 / p.tolerance, 1.0, 1e8);
  const double gamma = std::sqrt(kappa);

  BackendResult out;
  SDPA sdpa;
  sdpa.setDisplay(nullptr);
  sdpa.setResultFile(nullptr);
  sdpa.setParameterType(SDPA::PARAMETER_DEFAULT);
  sdpa.setParameterLambdaStar(std::max(100.0, gamma));
  sdpa.setParameterMaxIteration(p.max_iterations);
  sdpa.setParameterEpsilonStar(p.tolerance);
  sdpa.setParameterEpsilonDash(p.tolerance * gamma);  // its residuals are absolute: ~gamma, ~kappa
  sdpa.setNumThreads(1);

  const int nsdp = static_cast<int>(p.sdp.size());
  const int nblocks = nsdp + (p.lp.empty() ? 0 : 1);
  sdpa.inputConstraintNumber(p.variables);
  sdpa.inputBlockNumber(nblocks);
  for (int l = 0; l < nsdp; ++l) {
    sdpa.inputBlockSize(l + 1, p.sdp[static_cast<size_t>(l)].size);
    sdpa.inputBlockType(l + 1, SDPA::SDP);
  }
  if (!p.lp.empty()) {
    sdpa.inputBlockSize(nblocks, -static_cast<int>(p.lp.size()));  // LP blocks have negative sizes
    sdpa.inputBlockType(nblocks, SDPA::LP);
  }
  sdpa.initializeUpperTriangleSpace();
  sdpa.inputCVec(p.variables, kappa);  // minimise kappa u, u the last variable

  // F_0 = -constant, F_i = the coefficient of y_i; SDPA numbers variables, blocks, rows from 1.
  for (int l = 0; l < nsdp; ++l)
    for (const Entry& e : p.sdp[static_cast<size_t>(l)].entries)
      sdpa.inputElement(e.var + 1, l + 1, e.row + 1, e.col + 1, gamma * (e.var < 0 ? -e.value : e.value));
  for (size_t row = 0; row < p.lp.size(); ++row)
    for (const Entry& e : p.lp[row].entries) {
      const int i = static_cast<int>(row) + 1;
      sdpa.inputElement(e.var + 1, nblocks, i, i, gamma * (e.var < 0 ? -e.value : e.value));
    }
  sdpa.initializeUpperTriangle();
  sdpa.initializeSolve();
  sdpa.solve();

  const double* y = sdpa.getResultXVec();
  out.y = Eigen::Map<const Eigen::VectorXd>(y, p.variables);
  for (int l = 0; l < nsdp; ++l) {
    const int s = p.sdp[static_cast<size_t>(l)].size;
    const Eigen::Map<const Eigen::MatrixXd> Y(sdpa.getResultYMat(l + 1), s, s);  // column-major
    out.sdp_dual.push_back(0.5 * (Y + Y.transpose()) * gamma / kappa);
  }
  out.lp_dual = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p.lp.size()));
  if (!p.lp.empty())
    out.lp_dual = Eigen::Map<const Eigen::VectorXd>(sdpa.getResultYMat(nblocks), out.lp_dual.size()) * gamma / kappa;

  // The gap in u (whose optimum is in [0, 1]); pdFEAS with a gap below the tolerance is SDPA's
  // safeguard stopping a converged run (above).
  const SDPA::PhaseType phase = sdpa.getPhaseValue();
  out.iterations = sdpa.getIteration();
  const double primal = sdpa.getPrimalObj() / kappa, dual = sdpa.getDualObj() / kappa;
  const double gap = std::abs(primal - dual) / std::max(1.0, 0.5 * (std::abs(primal) + std::abs(dual)));
  out.verdict = verdict_of(phase);
  if (phase == SDPA::pdFEAS && gap <= p.tolerance) out.verdict = Verdict::Optimal;
  out.status = fmt::format("SDPA: {} after {} iterations, relative gap {:.2g}, feasibility errors {:.2g} (primal), "
                           "{:.2g} (dual)",
                           phase_words(phase), out.iterations, gap, sdpa.getPrimalError(), sdpa.getDualError());
  // SDPA's own last line adds to the phase only when it says something else ("Strange behavior :
  // primal < dual"); "pdINF criteria" would repeat it
  const std::string words = phase_words(phase), token = words.substr(0, words.find(' '));
  if (out.verdict != Verdict::Optimal)
    if (const std::string said = last_message(capture.text()); !said.empty() && said.find(token) == std::string::npos)
      out.status += fmt::format("; SDPA said: {}", said);
  return out;
}

}  // namespace loopdyn::sdp_detail
