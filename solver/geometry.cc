#include "solver/geometry.h"

#include <Eigen/SVD>
#include <cmath>
#include <sstream>

namespace handeye {

Pose MakePose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

QuatWxyz QuatFromRotation(const Eigen::Matrix3d& R) {
  // Eigen's conversion picks the largest diagonal term (Shepperd), so it is stable everywhere.
  Eigen::Quaterniond q(R);
  q.normalize();
  QuatWxyz out(q.w(), q.x(), q.y(), q.z());
  return out(0) < 0 ? QuatWxyz(-out) : out;
}

Eigen::Matrix3d RotationFromQuat(const QuatWxyz& q) {
  return Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
}

QuatWxyz QuatMultiply(const QuatWxyz& a, const QuatWxyz& b) { return QuatLeftMatrix(a) * b; }

QuatWxyz QuatConjugate(const QuatWxyz& q) { return {q(0), -q(1), -q(2), -q(3)}; }

Eigen::Matrix4d QuatLeftMatrix(const QuatWxyz& a) {
  const Eigen::Vector3d av = a.tail<3>();
  Eigen::Matrix4d L;
  L(0, 0) = a(0);
  L.block<1, 3>(0, 1) = -av.transpose();
  L.block<3, 1>(1, 0) = av;
  L.block<3, 3>(1, 1) = a(0) * Eigen::Matrix3d::Identity() + Skew(av);
  return L;
}

Eigen::Matrix4d QuatRightMatrix(const QuatWxyz& b) {
  const Eigen::Vector3d bv = b.tail<3>();
  Eigen::Matrix4d R;
  R(0, 0) = b(0);
  R.block<1, 3>(0, 1) = -bv.transpose();
  R.block<3, 1>(1, 0) = bv;
  R.block<3, 3>(1, 1) = b(0) * Eigen::Matrix3d::Identity() - Skew(bv);
  return R;
}

Eigen::Vector3d RotationVectorFromRotation(const Eigen::Matrix3d& R) {
  const QuatWxyz q = QuatFromRotation(R);  // w >= 0, so the angle lands in [0, pi]
  const Eigen::Vector3d v = q.tail<3>();
  const double sin_half = v.norm();
  if (sin_half < 1e-12) return 2.0 * v / q(0);  // first order: angle ≈ 2 sin(angle/2)
  const double angle = 2.0 * std::atan2(sin_half, q(0));
  return v * (angle / sin_half);
}

Eigen::Matrix3d RotationFromRotationVector(const Eigen::Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + Skew(rotation_vector);
  return Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix();
}

double RotationAngle(const Eigen::Matrix3d& R) {
  const QuatWxyz q = QuatFromRotation(R);
  return 2.0 * std::atan2(q.tail<3>().norm(), q(0));
}

double RotationDistance(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return RotationAngle(R_a * R_b.transpose());
}

Eigen::Matrix3d ProjectToRotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

bool IsRotationMatrix(const Eigen::Matrix3d& M, double tolerance, std::string* why) {
  const double orthonormality =
      (M.transpose() * M - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = M.determinant();
  if (!std::isfinite(orthonormality) || orthonormality > tolerance) {
    if (why) {
      std::ostringstream s;
      s << "rotation part is not orthonormal: max |RᵀR - I| = " << orthonormality << " exceeds "
        << tolerance;
      *why = s.str();
    }
    return false;
  }
  if (std::abs(det - 1.0) > tolerance) {
    if (why) {
      std::ostringstream s;
      s << "rotation part has determinant " << det << " (a reflection or scaling), expected +1";
      *why = s.str();
    }
    return false;
  }
  return true;
}

}  // namespace handeye
