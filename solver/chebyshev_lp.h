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
// Fails with kNumerical if Clp does not report an optimum.
Result<ChebyshevFit> SolveChebyshev(const Eigen::MatrixXd& M, const Eigen::VectorXd& c);

}  // namespace handeye
