// The L∞ fit (solver/chebyshev_lp.h) that IDQ's translation rests on: both of its ways (a working
// set grown by the violated rows, and the whole LP at once, the fallback) reach the optimum, on
// random systems and on ones whose worst rows are copies of one block (a working set of rank 2,
// as stops posted many times give).
#include "solver/chebyshev_lp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace handeye {
namespace {

using chebyshev_detail::LpStrategy;
using chebyshev_detail::SolveChebyshevBy;

double MaxResidual(const Eigen::MatrixXd& M, const Eigen::VectorXd& c, const Eigen::VectorXd& y) {
  return (M * y - c).cwiseAbs().maxCoeff();
}

// The objective is convex, so y is the minimum when no small step from it lowers max |My - c|:
// 300 random directions at three step sizes. Tolerance 1e-9 of the data's scale: Clp's own is
// 1e-10, the polished vertex is exact to rounding.
void ExpectOptimal(const Eigen::MatrixXd& M, const Eigen::VectorXd& c, const ChebyshevFit& fit) {
  const double scale = std::max(1.0, c.cwiseAbs().maxCoeff());
  EXPECT_NEAR(fit.tau, MaxResidual(M, c, fit.y), 1e-12 * scale) << "τ is not the fit's residual";
  std::mt19937 gen(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  double best = fit.tau;
  for (int k = 0; k < 300; ++k) {
    Eigen::VectorXd direction(M.cols());
    for (Eigen::Index j = 0; j < direction.size(); ++j) direction(j) = n01(gen);
    for (const double step : {1e-2, 1e-4, 1e-6}) {
      best = std::min(best, MaxResidual(M, c, fit.y + step * scale * direction.normalized()));
    }
  }
  EXPECT_GE(best, fit.tau - 1e-9 * scale) << "a step from y lowers the maximum residual";
}

struct System {
  Eigen::MatrixXd M;
  Eigen::VectorXd c;
};

System RandomSystem(int rows, std::mt19937& gen) {
  std::normal_distribution<double> n01(0.0, 1.0);
  System s{Eigen::MatrixXd(rows, 3), Eigen::VectorXd(rows)};
  for (int r = 0; r < rows; ++r) {
    for (int j = 0; j < 3; ++j) s.M(r, j) = n01(gen);
    s.c(r) = n01(gen);
  }
  return s;
}

// `copies` copies of one 4-row block of rank 2 with large right-hand sides (the rows the
// least-squares seed fits worst, so the first working set holds only them), then random rows.
System RepeatedBlockSystem(int copies, int others, std::mt19937& gen) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::Vector3d u(n01(gen), n01(gen), n01(gen)), v(n01(gen), n01(gen), n01(gen));
  Eigen::Matrix<double, 4, 3> block;
  Eigen::Vector4d rhs;
  for (int r = 0; r < 4; ++r) {
    block.row(r) = (n01(gen) * u + n01(gen) * v).transpose();
    rhs(r) = 5.0 * n01(gen);
  }
  System s = RandomSystem(4 * copies + others, gen);
  for (Eigen::Index k = 0; k < copies; ++k) {
    s.M.middleRows<4>(4 * k) = block;
    s.c.segment<4>(4 * k) = rhs;
  }
  return s;
}

void ExpectBothWaysOptimalAndEqual(const System& s) {
  const Result<ChebyshevFit> working = SolveChebyshevBy(LpStrategy::kWorkingSet, s.M, s.c);
  const Result<ChebyshevFit> whole = SolveChebyshevBy(LpStrategy::kWhole, s.M, s.c);
  const Result<ChebyshevFit> served = SolveChebyshev(s.M, s.c);
  ASSERT_TRUE(working.ok()) << working.error().ToString();
  ASSERT_TRUE(whole.ok()) << whole.error().ToString();
  ASSERT_TRUE(served.ok()) << served.error().ToString();
  ExpectOptimal(s.M, s.c, *working);
  ExpectOptimal(s.M, s.c, *whole);
  const double scale = std::max(1.0, s.c.cwiseAbs().maxCoeff());
  EXPECT_NEAR(working->tau, whole->tau, 1e-9 * scale);
  EXPECT_NEAR(served->tau, working->tau, 1e-12 * scale);
}

TEST(ChebyshevLp, BothWaysReachTheOptimumOnRandomSystems) {
  std::mt19937 gen(1);
  for (const int rows : {4, 7, 16, 17, 40, 300, 2000}) {
    SCOPED_TRACE(rows);
    ExpectBothWaysOptimalAndEqual(RandomSystem(rows, gen));
  }
}

TEST(ChebyshevLp, BothWaysReachTheOptimumWhenTheWorstRowsAreCopiesOfOneBlock) {
  std::mt19937 gen(2);
  for (const int copies : {4, 8, 30}) {
    for (const int others : {8, 100}) {
      SCOPED_TRACE(std::to_string(copies) + " copies, " + std::to_string(others) + " others");
      ExpectBothWaysOptimalAndEqual(RepeatedBlockSystem(copies, others, gen));
    }
  }
}

TEST(ChebyshevLp, NoRowsIsTheZeroFit) {
  const Eigen::MatrixXd M(0, 3);
  const Eigen::VectorXd c(0);
  const Result<ChebyshevFit> fit = SolveChebyshev(M, c);
  ASSERT_TRUE(fit.ok());
  EXPECT_EQ(fit->tau, 0.0);
  EXPECT_EQ(fit->y, Eigen::VectorXd::Zero(3));
}

}  // namespace
}  // namespace handeye
