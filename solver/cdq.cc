#include "solver/cdq.h"

#include <Eigen/SVD>
#include <cmath>

#include "solver/motion_quaternions.h"

namespace handeye {

namespace {

using Vector8d = Eigen::Matrix<double, 8, 1>;

Eigen::Matrix<double, 6, 8> DaniilidisBlock(const MotionDualQuats& m) {
  const Eigen::Vector3d av = m.a.real.tail<3>(), bv = m.b.real.tail<3>();
  const Eigen::Vector3d adv = m.a.dual.tail<3>(), bdv = m.b.dual.tail<3>();
  Eigen::Matrix<double, 6, 8> S = Eigen::Matrix<double, 6, 8>::Zero();
  S.block<3, 1>(0, 0) = av - bv;
  S.block<3, 3>(0, 1) = Skew(av + bv);
  S.block<3, 1>(3, 0) = adv - bdv;
  S.block<3, 3>(3, 1) = Skew(adv + bdv);
  S.block<3, 1>(3, 4) = av - bv;
  S.block<3, 3>(3, 5) = Skew(av + bv);
  return S;
}

// Roots of a s² + b s + c = 0 with the guards of algorithms.md: a ~ 0 gives the linear root; a
// discriminant negative within rounding is clamped to 0.
int QuadraticRoots(double a, double b, double c, double roots[2]) {
  const double scale = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (scale == 0.0) return 0;
  if (std::abs(a) <= 1e-12 * scale) {
    if (std::abs(b) <= 1e-12 * scale) return 0;
    roots[0] = -c / b;
    return 1;
  }
  double discriminant = b * b - 4.0 * a * c;
  if (discriminant < 0.0) {
    if (discriminant < -1e-9 * scale * scale) return 0;
    discriminant = 0.0;
  }
  // The numerically stable pair: no cancellation between -b and the square root.
  const double root = std::sqrt(discriminant);
  const double q = -0.5 * (b + (b >= 0 ? root : -root));
  roots[0] = q / a;
  roots[1] = q != 0.0 ? c / q : roots[0];
  return 2;
}

}  // namespace

Result<HandEyeEstimate> SolveCdq(std::span<const Motion> motions) {
  const std::vector<MotionDualQuats> dual_quats = NormalisedMotionDualQuats(motions);
  const Eigen::Index n = static_cast<Eigen::Index>(dual_quats.size());
  Eigen::MatrixXd T(6 * n, 8);
  for (Eigen::Index i = 0; i < n; ++i) {
    T.middleRows<6>(6 * i) = DaniilidisBlock(dual_quats[static_cast<std::size_t>(i)]);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(T, Eigen::ComputeFullV);
  const Vector8d v7 = svd.matrixV().col(6), v8 = svd.matrixV().col(7);
  const Eigen::Vector4d u1 = v7.head<4>(), v1 = v7.tail<4>();
  const Eigen::Vector4d u2 = v8.head<4>(), v2 = v8.tail<4>();

  // q·q' = 0 for x = λ1 v7 + λ2 v8, with s = λ1/λ2.
  double roots[2];
  const int count = QuadraticRoots(u1.dot(v1), u1.dot(v2) + u2.dot(v1), u2.dot(v2), roots);
  Vector8d x;
  if (count == 0) {
    // No finite s: λ2 = 0, the solution is v7 alone (scaled to |q| = 1).
    if (u1.norm() < 1e-12) return Error::Degenerate("Daniilidis: no unit real part in null space");
    x = v7 / u1.norm();
  } else {
    auto f = [&](double s) { return s * s * u1.dot(u1) + 2.0 * s * u1.dot(u2) + u2.dot(u2); };
    const double s = (count == 2 && f(roots[1]) > f(roots[0])) ? roots[1] : roots[0];
    const double lambda2 = 1.0 / std::sqrt(f(s));
    x = s * lambda2 * v7 + lambda2 * v8;
  }
  HandEyeEstimate estimate;
  estimate.X = PoseFromDualQuat({x.head<4>(), x.tail<4>()});
  return estimate;
}

}  // namespace handeye
