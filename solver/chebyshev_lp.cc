#include "solver/chebyshev_lp.h"

#include <coin/ClpSimplex.hpp>
#include <coin/CoinFinite.hpp>
#include <string>
#include <vector>

namespace handeye {

Result<ChebyshevFit> SolveChebyshev(const Eigen::MatrixXd& M, const Eigen::VectorXd& c) {
  const int rows = static_cast<int>(M.rows());
  const int unknowns = static_cast<int>(M.cols());
  const int columns = unknowns + 1;  // y, then τ
  const int lp_rows = 2 * rows;      // row 2k: M_k y - τ <= c_k;  row 2k+1: M_k y + τ >= c_k

  // Column-major sparse layout; every column is dense.
  std::vector<CoinBigIndex> starts(columns + 1);
  std::vector<int> row_index(static_cast<std::size_t>(columns) * lp_rows);
  std::vector<double> values(row_index.size());
  std::size_t at = 0;
  for (int col = 0; col < columns; ++col) {
    starts[col] = static_cast<CoinBigIndex>(at);
    for (int k = 0; k < rows; ++k) {
      const double below = col < unknowns ? M(k, col) : -1.0;
      const double above = col < unknowns ? M(k, col) : 1.0;
      row_index[at] = 2 * k;
      values[at++] = below;
      row_index[at] = 2 * k + 1;
      values[at++] = above;
    }
  }
  starts[columns] = static_cast<CoinBigIndex>(at);

  std::vector<double> col_lower(columns, -COIN_DBL_MAX), col_upper(columns, COIN_DBL_MAX);
  col_lower[unknowns] = 0.0;
  std::vector<double> objective(columns, 0.0);
  objective[unknowns] = 1.0;
  std::vector<double> row_lower(lp_rows), row_upper(lp_rows);
  for (int k = 0; k < rows; ++k) {
    row_lower[2 * k] = -COIN_DBL_MAX;
    row_upper[2 * k] = c(k);
    row_lower[2 * k + 1] = c(k);
    row_upper[2 * k + 1] = COIN_DBL_MAX;
  }

  ClpSimplex model;
  model.setLogLevel(0);
  model.loadProblem(columns, lp_rows, starts.data(), row_index.data(), values.data(),
                    col_lower.data(), col_upper.data(), objective.data(), row_lower.data(),
                    row_upper.data());
  model.setPrimalTolerance(1e-10);
  model.setDualTolerance(1e-10);
  // Slack basis is dual feasible (τ at its bound with cost 1, y free with cost 0): dual simplex.
  model.dual();
  if (!model.isProvenOptimal()) {
    return Error::Numerical("L∞ linear program not solved to optimality (Clp status " +
                            std::to_string(model.status()) + ")");
  }
  const double* solution = model.primalColumnSolution();
  ChebyshevFit fit;
  fit.y = Eigen::Map<const Eigen::VectorXd>(solution, unknowns);
  fit.tau = (M * fit.y - c).cwiseAbs().maxCoeff();
  return fit;
}

}  // namespace handeye
