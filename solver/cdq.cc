#include "solver/cdq.h"

#include <Eigen/SVD>
#include <cmath>

#include "solver/motion_quaternions.h"
#include "solver/streaming_qr.h"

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

// Roots of a s² + b s + c = 0 (a != 0); a discriminant negative within rounding is clamped to 0.
int QuadraticRoots(double a, double b, double c, double roots[2]) {
  double discriminant = b * b - 4.0 * a * c;
  if (discriminant < 0.0) {
    if (discriminant < -1e-9 * std::max(b * b, std::abs(4.0 * a * c))) return 0;
    discriminant = 0.0;
  }
  // The numerically stable pair: no cancellation between -b and the square root.
  const double root = std::sqrt(discriminant);
  const double q = -0.5 * (b + (b >= 0 ? root : -root));
  roots[0] = q / a;
  roots[1] = q != 0.0 ? c / q : roots[0];
  return 2;
}

// Squared norm of the real part of the unit vector along λ1 v7 + λ2 v8 (v7, v8 orthonormal).
double RealPartWeight(double lambda1, double lambda2, const Eigen::Vector4d& u1,
                      const Eigen::Vector4d& u2) {
  return (lambda1 * u1 + lambda2 * u2).squaredNorm() / (lambda1 * lambda1 + lambda2 * lambda2);
}

}  // namespace

Result<HandEyeEstimate> SolveCdq(std::span<const Motion> motions) {
  const std::vector<MotionDualQuats> dual_quats = NormalisedMotionDualQuats(motions);
  // The stacked T (6n x 8) enters only through its right singular vectors, which its streaming R
  // factor shares: linear time and O(1) memory in the number of motions.
  StreamingQr<8> qr;
  for (const MotionDualQuats& m : dual_quats) qr.Add(DaniilidisBlock(m));
  Eigen::JacobiSVD<Eigen::Matrix<double, 8, 8>> svd(qr.R(), Eigen::ComputeFullV);
  const Vector8d v7 = svd.matrixV().col(6), v8 = svd.matrixV().col(7);
  const Eigen::Vector4d u1 = v7.head<4>(), v1 = v7.tail<4>();
  const Eigen::Vector4d u2 = v8.head<4>(), v2 = v8.tail<4>();

  // q·q' = 0 for x = λ1 v7 + λ2 v8 is a s² + b s + c = 0 in s = λ1/λ2. The null space always holds
  // the spurious direction (0, q), which satisfies q·q' = 0 with no real part; the true solution
  // is the other root, the one with the largest f(s) = |s u1 + u2|² (Daniilidis eq. 35).
  const double a = u1.dot(v1), b = u1.dot(v2) + u2.dot(v1), c = u2.dot(v2);
  const double scale = std::max({std::abs(a), std::abs(b), std::abs(c)});
  double lambda1 = 1.0, lambda2 = 0.0;
  if (std::abs(a) <= 1e-12 * scale) {
    // Leading coefficient ~0: one root is s = -c/b, the other s = ∞ (λ2 = 0, v7 alone). Choose by
    // the real part's weight, which stays meaningful at infinity (the limit of the f rule).
    if (std::abs(b) > 1e-12 * scale &&
        RealPartWeight(-c / b, 1.0, u1, u2) > RealPartWeight(1.0, 0.0, u1, u2)) {
      lambda1 = -c / b;
      lambda2 = 1.0;
    }
  } else {
    double roots[2] = {0.0, 0.0};
    // Data that fit one X, with noise small against the motions, keep it near the null space and
    // so have a real root. No real root means the motions are far from those of one rigid X: the
    // data's fault, not the solver's (a robot and a camera pose that do not belong together, mixed
    // conventions).
    if (QuadraticRoots(a, b, c, roots) == 0) {
      return Error::Inconsistent(
          "Daniilidis: no unit dual quaternion fits the motions (its constraint has no real "
          "root): the robot and camera motions are not those of one rigid transform; check the "
          "pairing and the pose conventions");
    }
    auto f = [&](double s) { return s * s * u1.dot(u1) + 2.0 * s * u1.dot(u2) + u2.dot(u2); };
    lambda1 = f(roots[1]) > f(roots[0]) ? roots[1] : roots[0];
    lambda2 = 1.0;
  }
  Vector8d x = lambda1 * v7 + lambda2 * v8;
  const double real_norm = x.head<4>().norm();
  if (!(real_norm > 1e-12)) return Error::Degenerate("Daniilidis: no unit real part in null space");
  x /= real_norm;  // |q| = 1: λ2 = 1/sqrt(f(s)) for finite roots
  HandEyeEstimate estimate;
  estimate.X = PoseFromDualQuat({x.head<4>(), x.tail<4>()});
  return estimate;
}

}  // namespace handeye
