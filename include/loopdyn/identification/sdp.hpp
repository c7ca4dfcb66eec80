#pragma once
/// \file sdp.hpp
/// Linear least squares under linear matrix inequalities, solved as a semidefinite program by
/// SDPA 7.3 or DSDP 5.8: the numerical core of physically consistent identification (Wensing,
/// Kim & Slotine 2017, "Linear matrix inequalities for physically consistent inertial parameter
/// identification": the pseudo-inertia matrix of every body positive semidefinite).
///
/// The problem (x in R^n, R m x n dense, K blocks of sizes s_k):
///
///     minimise    f(x) = || R x - r ||^2
///     subject to  F_k(x) = C_k + sum_i x_i A_{k,i}  >= 0   (positive semidefinite), k = 1..K
///
/// C_k and A_{k,i} are symmetric s_k x s_k; a block lists only its nonzero A_{k,i}. 1 x 1 blocks
/// are linear inequalities c + a^T x >= 0 (bounds: x_i - c >= 0).
///
/// The SDP. A Householder QR of the column-scaled R (below), R D = Q [U; 0] with U p x n upper
/// trapezoidal, p = min(m, n), splits the residual into its parts in the range of R and in the
/// orthogonal complement:
///
///     || R x - r ||^2 = rho^2 || U z - b ||^2 + || r_perp ||^2,   rho b = Q_1^T r,  r_perp = (I - Q_1 Q_1^T) r
///
/// (x = rho D z), so that the objective block has size p + 1 <= n + 1 whatever the number of rows
/// (thousands of samples of an excitation), and U keeps R's conditioning (the normal equations
/// R^T R would square it). The SDP minimises the norm, not its square:
///
///     minimise  u   subject to   [[u, (U z - b)^T], [U z - b, u I_p]] >= 0,   G_k(z) >= 0  (all k)
///
/// (the arrow matrix is PSD iff u >= ||U z - b||: a second-order cone as an LMI). The epigraph of
/// the square, [[t, (U z - b)^T], [U z - b, I_p]] >= 0 (Schur complement: t >= ||U z - b||^2), has
/// the same block size but only bounds ||U z - b||^2 <= t: when the constraints are inactive the
/// reduced residual U z* - b is 0, so an interior-point gap g leaves errors of sqrt(g) in x
/// (measured: 1.5e-7 relative at a gap of 2e-10); u >= ||U z - b|| bounds the residual by the gap
/// itself (errors below 1e-9 in the same test). The reported objective is ||R x - r||^2 evaluated
/// at the returned x (= rho^2 u^2 + ||r_perp||^2 at the optimum).
///
/// Scaling (inertial parameters span 1e-3 .. 1e3: masses in kg, first moments in kg m, inertias
/// in kg m^2). With `SdpOptions::scale` (default):
///   - variables: x_j = rho / ||R_j|| z_j (R_j the j-th column), so that the columns of U are unit
///     vectors, with rho = ||Q_1^T r|| (||r|| when that is 0, 1 when r = 0) so that b is a unit
///     vector: the least-squares z is O(1) unless R is ill conditioned, and 0 <= u <= 1 at the
///     optimum. A variable with a zero column of R (only the blocks constrain it) gets
///     x_j = z_j / max_k max |A_{k,j}|.
///   - blocks: G_k(z) = S_k F_k(x(z)) S_k with S_k diagonal, S_k(a, a) = 1 / sqrt(|C_k(a,a)| + sum_j
///     |A_{k,j}(a,a)| x_j / z_j): a congruence (it keeps positive semidefiniteness) that makes
///     the diagonal of each block O(1) (Jacobi equilibration; for 1 x 1 blocks: each inequality
///     divided by its size).
/// Both solvers see a problem whose data are O(1) and whose solution is O(1) when the data of
/// the user's problem are merely badly scaled (tests: columns and blocks scaled by 1e-3 .. 1e3).
/// Variables that appear nowhere (zero column of R and in no block) are not given to the
/// solvers: x_j = start_j (0 without a start). Blocks that do not depend on x are checked here
/// (NumericalError when not PSD) and not given to the solvers.
///
/// Well-posedness. Interior-point methods need a strictly feasible point (Slater): write an
/// equality as a substitution, not as two opposite inequalities. When R does not determine x
/// (rank below the number of variables, e.g. standard parameters that are not identifiable),
/// the minimisers form a set that only the blocks bound; a minimiser is returned, the status
/// says "R has rank r for n variables", and SDPA may then not certify it (converged = false:
/// its Schur matrix becomes singular on the optimal face); add rows lambda (x - x_prior) to
/// choose one.
///
/// Solvers: SDPA (primal-dual interior-point, Fujisawa, Kojima, Nakata, Yamashita) solves
/// min c^T y s.t. sum_i y_i F_i - F_0 >= 0, our problem with y = (z, u); DSDP (dual-scaling,
/// Benson & Ye) solves max b^T y s.t. C - sum_i y_i A_i >= 0, the same with b = -e_u. The 1 x 1
/// blocks go into SDPA's LP block and DSDP's LP cone. SDPA 7.3 ends every run whose absolute gap
/// falls below 1e-6 (a safeguard that ignores its epsilonStar): its objective is multiplied by
/// 1e-5 / tolerance (and its blocks by the square root, to keep its primal and dual matrices of
/// one size) so that this happens at a gap of tolerance / 10 in u. DSDP is asked for a gap of
/// tolerance / 100, at which its points are as accurate as SDPA's.
///
/// Side effects: none visible to the caller, with one caveat. Both solvers are kept silent (no
/// display, no result file, no monitor; tests capture stdout and stderr). SDPA writes some
/// diagnostics to std::cout regardless (its rMessage macro, e.g. "Cholesky failed by NUMERICAL
/// ERROR"); while SDPA runs, std::cout's buffer is therefore swapped for a private one, and the
/// last line SDPA wrote is quoted in the status of a result that is not converged. Text that
/// another thread writes to std::cout during an SDPA solve is lost. Solves are serialised per
/// solver (one SDPA and one DSDP solve at a time per process: std::cout above, SDPA's MUMPS
/// interface, DSDP's file-scope event log); SDPA runs with one thread (deterministic results).
/// SDPA calls exit() on malformed input data; the data this layer builds are well formed.

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace loopdyn {

/// One linear matrix inequality F(x) = constant + sum over terms of x_i * coefficient >= 0.
struct LmiBlock {
  int size = 0;              ///< s_k >= 1
  Eigen::MatrixXd constant;  ///< C_k, s_k x s_k symmetric (an empty matrix: zero)
  /// (variable index i in 0..n-1, A_{k,i} s_k x s_k symmetric); an index may appear more than
  /// once (the coefficients add up); variables not listed have A_{k,i} = 0.
  std::vector<std::pair<int, Eigen::MatrixXd>> terms;
  std::string name;  ///< for messages, e.g. "pseudo-inertia of body 3"
};

/// minimise ||R x - r||^2 subject to every block F_k(x) >= 0.
struct LmiLeastSquares {
  Eigen::MatrixXd R;  ///< m x n, n >= 1 (m may be 0: a pure feasibility problem)
  Eigen::VectorXd r;  ///< m
  std::vector<LmiBlock> blocks;
  /// Optional (empty or n entries): DSDP's initial point (it need not be feasible), and the value
  /// of the variables that neither R nor a block involves. SDPA, a primal-dual method, starts
  /// from its own interior point (a primal point alone does not help it).
  Eigen::VectorXd start;
};

enum class SdpSolver { SDPA, DSDP };

/// "SDPA" or "DSDP".
const char* solver_name(SdpSolver solver);

struct SdpOptions {
  SdpSolver solver = SdpSolver::SDPA;
  /// Duality gap at which the solver stops, in the scaled problem (whose optimal u is in [0, 1];
  /// see the file comment for how each solver is told); also SDPA's relative feasibility
  /// error. x is then accurate to about the tolerance where no block is active, somewhat less on
  /// a curved boundary (an active block larger than 1 x 1: 5e-9 by SDPA, 6e-8 by DSDP at 1e-9
  /// on tests/identification's 2 x 2 block; 1e-6 by both at 1e-6).
  double tolerance = 1e-9;
  int max_iterations = 200;
  /// Scale variables and blocks (see the file comment); off only to study the solvers on the raw
  /// data.
  bool scale = true;
};

struct SdpResult {
  Eigen::VectorXd x;     ///< n, the minimiser (one of them when it is not unique)
  double objective = 0;  ///< ||R x - r||^2 at the returned x (r_perp included)
  /// The solver certifies optimality to `tolerance` (SDPA: pdOPT, or pdFEAS with the gap below
  /// the tolerance; DSDP: converged with both problems feasible). false: x is feasible (the
  /// scaled blocks' eigenvalues >= -sqrt(tolerance)) but not certified, e.g. at the iteration
  /// limit; the status says why.
  bool converged = false;
  /// The solver's verdict in words, e.g. "SDPA: pdOPT (optimal) after 12 iterations, relative
  /// gap 1.3e-10, feasibility errors 5.7e-14 (primal), 3.6e-12 (dual)"; on a result that is not
  /// converged, also what the solver said.
  std::string status;
  int iterations = 0;
  /// The smallest eigenvalue over all F_k(x) (in the blocks' own units; +infinity without
  /// blocks): >= 0 up to the tolerance at a solution, about 0 where a constraint is active.
  double min_eigenvalue = 0;
  /// The Lagrange multipliers Y_k >= 0 of the blocks (s_k x s_k, in the order of `blocks`),
  /// scaled back to the problem as given: at a solution the KKT conditions
  ///   2 R^T (R x - r) = ( sum_k <A_{k,i}, Y_k> )_i,   <Y_k, F_k(x)> = 0
  /// hold to the solver's accuracy.
  std::vector<Eigen::MatrixXd> multipliers;
};

/// F(x) = constant + sum x_i A_i of one block (s x s); `x` must have every variable the block
/// names (std::invalid_argument otherwise).
Eigen::MatrixXd lmi_value(const LmiBlock& block, const Eigen::VectorXd& x);

/// Solves the problem (file comment). Throws std::invalid_argument when the sizes do not fit
/// (r, start, a block's constant or coefficient, a variable index out of range, a matrix that is
/// not symmetric or not finite; the message names the block by index and name) or an option is
/// out of range; NumericalError when the constraints have no common point (the solver's
/// infeasibility verdict) or the solver fails without a feasible point, with the solver's status
/// in words. A result that is feasible but not certified optimal (e.g. the iteration limit) is
/// returned with converged = false.
SdpResult solve_lmi_least_squares(const LmiLeastSquares& problem, const SdpOptions& options = {});

}  // namespace loopdyn
