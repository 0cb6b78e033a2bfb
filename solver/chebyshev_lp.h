// Exact Chebyshev (L∞) linear fit by linear programming, on COIN-OR Clp.
#pragma once

#include <Eigen/Core>

#include "solver/status.h"

namespace handeye {

struct ChebyshevFit {
  Eigen::VectorXd y;  // the minimiser
  double tau = 0.0;   // max_k |(M y - c)_k| at y
};

// Minimises max_k |(M y - c)_k| over y as the LP
//     minimise τ  subject to  M y - τ 1 <= c,  -M y - τ 1 <= -c,  τ >= 0.
// By constraint generation from a working set of the rows fitted worst; should Clp not prove a
// working set's LP optimal, the whole LP in one model. Fails with kNumerical if neither is.
Result<ChebyshevFit> SolveChebyshev(const Eigen::MatrixXd& M, const Eigen::VectorXd& c);

namespace chebyshev_detail {

// SolveChebyshev's two ways, each on its own (for tests): a working set grown by the violated
// rows, or every row at once.
enum class LpStrategy { kWorkingSet, kWhole };
Result<ChebyshevFit> SolveChebyshevBy(LpStrategy strategy, const Eigen::MatrixXd& M,
                                      const Eigen::VectorXd& c);

}  // namespace chebyshev_detail

}  // namespace handeye
