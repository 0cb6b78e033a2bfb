#include "solver/chebyshev_lp.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <coin/ClpSimplex.hpp>
#include <coin/CoinFinite.hpp>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

// Solved by constraint generation (a cutting-plane active-set method) on Clp's dual simplex.
//
// The full LP has 2·rows constraints but, with `unknowns` + 1 variables, its optimum is fixed by at
// most unknowns + 1 of them. Solving it whole makes every simplex iteration cost O(rows) in Clp's
// factorisation updates and steepest-edge weights (IDQ at 30 stops: 3480 LP rows, ~2.5 ms, almost
// all in ClpDualRowSteepest::updateWeights and CoinFactorization::updateColumnU). Instead:
//
//   1. Seed y with the least-squares fit and put the residual rows it fits worst in a working set.
//   2. Solve the LP on the working set only (a few dozen rows: tens of microseconds).
//   3. Check every residual row at that solution. If none exceeds the working set's optimum τ_W,
//      y is optimal for the full problem: τ_W is a lower bound on the full optimum (fewer
//      constraints) and y attains it. Otherwise add the worst violators and re-solve; Clp's dual
//      simplex restarts from the previous optimal basis (the added rows' slacks enter it as basic),
//      the warm start dual simplex is made for: later rounds take 1 to 3 iterations.
//
// Each round adds at least one row that is not yet in the set, so the loop always ends (at worst
// with the whole LP); on hand-eye data it takes 2 to 5 rounds. The answer is an optimum of the
// full LP, to Clp's tolerances (when the optimum is not unique, possibly a different optimal y).

namespace handeye {

namespace {

constexpr int kInitialRows = 16;   // residual rows in the first working set
constexpr int kRowsPerRound = 16;  // most violated rows added per round
constexpr double kLpTolerance = 1e-10;
// A row outside the working set counts as violated when it exceeds τ_W by more than this
// (relative to the data's scale): tighter than the LP's own tolerance, so stopping never costs
// accuracy.
constexpr double kViolationTolerance = 1e-12;

// Adds the two LP rows of each residual row k in `ks`: M_k y - τ <= c_k and M_k y + τ >= c_k.
// `lp_rows` gets (k, sign of τ) for each LP row added.
void AddResidualRows(const Eigen::MatrixXd& M, const Eigen::VectorXd& c, const std::vector<int>& ks,
                     ClpSimplex& model, std::vector<std::pair<int, double>>& lp_rows) {
  const int unknowns = static_cast<int>(M.cols());
  std::vector<CoinBigIndex> starts;
  std::vector<int> columns;
  std::vector<double> values, lower, upper;
  starts.reserve(2 * ks.size() + 1);
  columns.reserve(2 * ks.size() * static_cast<std::size_t>(unknowns + 1));
  values.reserve(columns.capacity());
  for (int k : ks) {
    for (const double tau_sign : {-1.0, 1.0}) {
      starts.push_back(static_cast<CoinBigIndex>(columns.size()));
      for (int j = 0; j < unknowns; ++j) {
        columns.push_back(j);
        values.push_back(M(k, j));
      }
      columns.push_back(unknowns);
      values.push_back(tau_sign);
      lp_rows.emplace_back(k, tau_sign);
      lower.push_back(tau_sign < 0 ? -COIN_DBL_MAX : c(k));
      upper.push_back(tau_sign < 0 ? c(k) : COIN_DBL_MAX);
    }
  }
  starts.push_back(static_cast<CoinBigIndex>(columns.size()));
  model.addRows(static_cast<int>(lower.size()), lower.data(), upper.data(), starts.data(),
                columns.data(), values.data());
}

// The indices in `candidates` of the `count` largest |residual| values, largest first.
std::vector<int> Worst(std::vector<int> candidates, const Eigen::VectorXd& residual, int count) {
  const auto larger = [&residual](int a, int b) {
    return std::abs(residual(a)) > std::abs(residual(b));
  };
  const std::size_t keep = std::min(candidates.size(), static_cast<std::size_t>(count));
  std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(keep),
                    candidates.end(), larger);
  candidates.resize(keep);
  return candidates;
}

// The optimal vertex recomputed in full precision from Clp's optimal basis: the LP rows Clp holds
// at a bound (the active constraints M_k y ∓ τ = c_k, in `lp_rows` order: residual row, sign of τ)
// solved as one linear system. Clp's own primal values satisfy those equations only to its
// tolerance (1e-10), which on an ill-conditioned M (two motions, exact data, τ = 0: a degenerate
// vertex) moves y by ~1e-8; the system's solution is the vertex to rounding. Returns false if there
// is nothing to solve.
bool PolishVertex(const Eigen::MatrixXd& M, const Eigen::VectorXd& c, const ClpSimplex& model,
                  const std::vector<std::pair<int, double>>& lp_rows, Eigen::VectorXd& y) {
  const int unknowns = static_cast<int>(M.cols());
  // τ held at its bound 0 by Clp: solve for y alone with τ = 0.
  const bool tau_at_zero = model.getColumnStatus(unknowns) != ClpSimplex::basic;
  std::vector<int> active;
  for (int row = 0; row < static_cast<int>(lp_rows.size()); ++row) {
    if (model.getRowStatus(row) != ClpSimplex::basic) active.push_back(row);
  }
  const int variables = tau_at_zero ? unknowns : unknowns + 1;
  if (static_cast<int>(active.size()) < variables) return false;
  Eigen::MatrixXd system(static_cast<Eigen::Index>(active.size()), variables);
  Eigen::VectorXd rhs(system.rows());
  for (Eigen::Index i = 0; i < system.rows(); ++i) {
    const auto [k, tau_sign] =
        lp_rows[static_cast<std::size_t>(active[static_cast<std::size_t>(i)])];
    system.row(i).head(unknowns) = M.row(k);
    if (!tau_at_zero) system(i, unknowns) = tau_sign;
    rhs(i) = c(k);
  }
  const Eigen::VectorXd solution = system.colPivHouseholderQr().solve(rhs);
  if (!solution.allFinite()) return false;
  y = solution.head(unknowns);
  return true;
}

}  // namespace

namespace chebyshev_detail {

Result<ChebyshevFit> SolveChebyshevBy(LpStrategy strategy, const Eigen::MatrixXd& M,
                                      const Eigen::VectorXd& c) {
  const int rows = static_cast<int>(M.rows());
  const int unknowns = static_cast<int>(M.cols());
  const int columns = unknowns + 1;  // y, then τ
  if (rows == 0) return ChebyshevFit{Eigen::VectorXd::Zero(unknowns), 0.0};

  // 1. Least-squares seed (normal equations: only a guess at which rows will be active).
  Eigen::VectorXd y = (M.transpose() * M).ldlt().solve(M.transpose() * c);
  if (!y.allFinite()) y.setZero();
  Eigen::VectorXd residual = M * y - c;

  ClpSimplex model;
  model.setLogLevel(0);
  std::vector<double> col_lower(columns, -COIN_DBL_MAX), col_upper(columns, COIN_DBL_MAX);
  col_lower[unknowns] = 0.0;
  std::vector<double> objective(columns, 0.0);
  objective[unknowns] = 1.0;
  const std::vector<CoinBigIndex> empty_starts(columns + 1, 0);
  model.loadProblem(columns, 0, empty_starts.data(), nullptr, nullptr, col_lower.data(),
                    col_upper.data(), objective.data(), nullptr, nullptr);
  model.setPrimalTolerance(kLpTolerance);
  model.setDualTolerance(kLpTolerance);

  std::vector<char> in_working_set(rows, 0);
  std::vector<std::pair<int, double>> lp_rows;  // per LP row: residual row k, sign of τ
  std::vector<int> add(rows);
  std::iota(add.begin(), add.end(), 0);
  if (strategy == LpStrategy::kWorkingSet) add = Worst(std::move(add), residual, kInitialRows);
  const double scale = std::max(1.0, c.cwiseAbs().maxCoeff());
  for (;;) {
    for (int k : add) in_working_set[k] = 1;
    AddResidualRows(M, c, add, model, lp_rows);
    // 2. The slack basis (and every later optimal basis with new slacks basic) is dual feasible:
    //    τ at its bound with cost 1, y free with cost 0. Dual simplex. The whole LP: Clp's own
    //    driver (presolve, then the algorithm it chooses).
    if (strategy == LpStrategy::kWorkingSet) {
      model.dual();
    } else {
      model.initialSolve();
    }
    if (!model.isProvenOptimal()) {
      return Error::Numerical("L∞ linear program not solved to optimality (Clp status " +
                              std::to_string(model.status()) + ")");
    }
    const double* solution = model.primalColumnSolution();
    y = Eigen::Map<const Eigen::VectorXd>(solution, unknowns);
    const double tau_working = solution[unknowns];
    residual = M * y - c;
    // 3. Rows outside the working set that the working set's optimum violates.
    std::vector<int> violated;
    const double limit = tau_working + kViolationTolerance * scale;
    for (int k = 0; k < rows; ++k) {
      if (!in_working_set[k] && std::abs(residual(k)) > limit) violated.push_back(k);
    }
    if (violated.empty()) break;
    add = Worst(std::move(violated), residual, kRowsPerRound);
  }

  ChebyshevFit fit;
  fit.y = y;
  fit.tau = residual.cwiseAbs().maxCoeff();
  // 4. The vertex in full precision, kept only if it is at least as good (so never worse than Clp).
  Eigen::VectorXd polished;
  if (PolishVertex(M, c, model, lp_rows, polished)) {
    const double polished_tau = (M * polished - c).cwiseAbs().maxCoeff();
    if (polished_tau <= fit.tau) {
      fit.y = polished;
      fit.tau = polished_tau;
    }
  }
  return fit;
}

}  // namespace chebyshev_detail

Result<ChebyshevFit> SolveChebyshev(const Eigen::MatrixXd& M, const Eigen::VectorXd& c) {
  using chebyshev_detail::LpStrategy;
  Result<ChebyshevFit> fit = chebyshev_detail::SolveChebyshevBy(LpStrategy::kWorkingSet, M, c);
  if (fit) return fit;
  // Clp's dual simplex once ended a working set's LP as dual infeasible (status 2), in a test
  // run, on 128 stops of 12 poses each posted many times; it could not be made to happen again.
  // The LP is bounded (τ >= 0) and feasible, so that is a numerical failure of that path: the
  // whole LP, in a model of its own, is solved instead.
  Result<ChebyshevFit> whole = chebyshev_detail::SolveChebyshevBy(LpStrategy::kWhole, M, c);
  if (whole) return whole;
  return Error::Numerical(fit.error().message + "; the whole program: " + whole.error().message);
}

}  // namespace handeye
