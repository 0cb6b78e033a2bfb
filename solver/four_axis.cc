#include "solver/four_axis.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>

namespace handeye {

namespace {

// Rotations this close to 180° have axes whose sign is noise: left out of the axis averages
// unless nothing else is left.
constexpr double kMaxAxisAngleRad = DegToRad(170.0);

// Unit vectors u, v completing k to a right-handed frame (u, v, k).
void PlaneBasis(const Eigen::Vector3d& k, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  const Eigen::Vector3d helper =
      std::abs(k.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  u = (helper - helper.dot(k) * k).normalized();
  v = k.cross(u);
}

// Angle-weighted axes of the robot (a) and camera (b) sides, each sign-aligned with `k`; motions
// beyond kMaxAxisAngleRad are used only when `wide` is set.
void AccumulateAxes(std::span<const Motion> motions, double min_angle_rad, bool wide,
                    const Eigen::Vector3d* k, Eigen::Matrix3d& scatter_a, Eigen::Vector3d& sum_b) {
  for (const Motion& m : motions) {
    const Eigen::Vector3d alpha = RotationVectorFromRotation(m.A.linear());
    const Eigen::Vector3d beta = RotationVectorFromRotation(m.B.linear());
    const double angle = alpha.norm();
    if (angle < min_angle_rad || beta.norm() < min_angle_rad) continue;
    if (!wide && angle > kMaxAxisAngleRad) continue;
    const Eigen::Vector3d a = alpha / angle, b = beta.normalized();
    scatter_a += angle * a * a.transpose();
    if (k != nullptr) sum_b += angle * (a.dot(*k) < 0 ? -b : b);
  }
}

}  // namespace

Eigen::Vector3d CommonRotationAxis(std::span<const Motion> motions, double min_angle_rad) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  Eigen::Vector3d unused = Eigen::Vector3d::Zero();
  AccumulateAxes(motions, min_angle_rad, false, nullptr, scatter, unused);
  if (scatter.trace() <= 0.0)
    AccumulateAxes(motions, min_angle_rad, true, nullptr, scatter, unused);
  if (scatter.trace() <= 0.0) return Eigen::Vector3d::UnitZ();
  Eigen::Vector3d k = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(2);
  if (k.z() < 0.0) k = -k;
  return k.normalized();
}

Eigen::Vector3d AxisInYFrame(const Eigen::Vector3d& axis_x, std::span<const PosePair> pairs,
                             Configuration configuration) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const PosePair& pair : pairs) {
    const Eigen::Matrix3d& R = pair.T_base_flange.linear();
    sum += configuration == Configuration::kEyeInHand ? Eigen::Vector3d(R * axis_x)
                                                      : Eigen::Vector3d(R.transpose() * axis_x);
  }
  return sum.norm() > 0.0 ? Eigen::Vector3d(sum.normalized()) : axis_x;
}

OneAxisGeometry AnalyseOneAxis(std::span<const Motion> usable, std::span<const PosePair> pairs,
                               Configuration configuration, double min_angle_rad) {
  OneAxisGeometry g;
  g.axis_x = CommonRotationAxis(usable, min_angle_rad);
  g.axis_y = AxisInYFrame(g.axis_x, pairs, configuration);
  g.axis_base = configuration == Configuration::kEyeInHand ? g.axis_y : g.axis_x;
  if (pairs.empty()) return g;

  // Flange positions projected onto the plane orthogonal to k, centred: their scatter's two
  // largest eigenvalues are the spread along the principal directions of that plane.
  const Eigen::Vector3d& k = g.axis_base;
  const Eigen::Matrix3d project = Eigen::Matrix3d::Identity() - k * k.transpose();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const PosePair& pair : pairs) mean += project * pair.T_base_flange.translation();
  mean /= static_cast<double>(pairs.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const PosePair& pair : pairs) {
    const Eigen::Vector3d d = project * pair.T_base_flange.translation() - mean;
    scatter += d * d.transpose();
  }
  scatter /= static_cast<double>(pairs.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  g.plane_spread_m[0] = std::sqrt(std::max(0.0, eigen.eigenvalues()(2)));
  g.plane_spread_m[1] = std::sqrt(std::max(0.0, eigen.eigenvalues()(1)));
  g.weak_direction_base = eigen.eigenvectors().col(1);
  return g;
}

Result<HandEyeEstimate> SolveOneAxis(std::span<const Motion> rotating,
                                     std::span<const Motion> motions, const Eigen::Vector3d& axis_x,
                                     double x_along_axis_m) {
  const Eigen::Vector3d k = axis_x.normalized();
  // Step 1: the tilt of R_X from the axes: R_X b = k, R_X = Rot(k, φ) R_0 with R_0 b = k.
  Eigen::Matrix3d unused = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  AccumulateAxes(rotating, 0.0, false, &k, unused, b);
  if (b.norm() == 0.0) AccumulateAxes(rotating, 0.0, true, &k, unused, b);
  if (b.norm() == 0.0) return Error::Degenerate("no rotating motion to align the camera's axis");
  const Eigen::Matrix3d R_0 =
      Eigen::Quaterniond::FromTwoVectors(b.normalized(), k).toRotationMatrix();

  // Step 2: (t⊥, c, s) from the translation equations, linear with c = cos φ, s = sin φ:
  //   (R_A - I)[u v] t⊥ - c w⊥ - s (k × w) = -t_A - h (R_A - I) k + (k·w) k,   w = R_0 t_B.
  Eigen::Vector3d u, v;
  PlaneBasis(k, u, v);
  Eigen::Matrix<double, 3, 2> plane;
  plane << u, v;
  const double h = x_along_axis_m;
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (const Motion& m : motions) {
    const Eigen::Matrix3d M = m.A.linear() - Eigen::Matrix3d::Identity();
    const Eigen::Vector3d w = R_0 * m.B.translation();
    const Eigen::Vector3d w_perp = w - w.dot(k) * k;
    Eigen::Matrix<double, 3, 4> rows;
    rows << M * plane, -w_perp, -k.cross(w);
    const Eigen::Vector3d target = -m.A.translation() - h * (M * k) + w.dot(k) * k;
    normal += rows.transpose() * rows;
    rhs += rows.transpose() * target;
  }
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(normal, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector4d& sigma = svd.singularValues();
  if (!(sigma(0) > 0.0) || sigma(3) < 1e-12 * sigma(0)) {
    return Error::Degenerate(
        "all motions rotate about one axis and the robot only turned about one fixed line: "
        "translate the robot in two horizontal directions between stops");
  }
  const Eigen::Vector4d z = svd.solve(rhs);
  const double phi = std::atan2(z(3), z(2));
  const Eigen::Matrix3d R_X = Eigen::AngleAxisd(phi, k).toRotationMatrix() * R_0;

  // Step 3: t⊥ again with φ fixed (least squares over the same rows).
  Eigen::Matrix2d normal_t = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs_t = Eigen::Vector2d::Zero();
  for (const Motion& m : motions) {
    const Eigen::Matrix3d M = m.A.linear() - Eigen::Matrix3d::Identity();
    const Eigen::Matrix<double, 3, 2> rows = M * plane;
    const Eigen::Vector3d target = R_X * m.B.translation() - m.A.translation() - h * (M * k);
    normal_t += rows.transpose() * rows;
    rhs_t += rows.transpose() * target;
  }
  const Eigen::Vector2d t_perp = normal_t.ldlt().solve(rhs_t);
  HandEyeEstimate estimate;
  estimate.X = MakePose(R_X, plane * t_perp + h * k);
  return estimate;
}

void ApplyAxisConstraint(const OneAxisGeometry& geometry, const AxisConstraint& constraint, Pose& X,
                         Pose& Y) {
  double shift = 0.0;
  switch (constraint.kind) {
    case AxisConstraint::Kind::kNone:
      return;
    case AxisConstraint::Kind::kXAlongAxis:
      shift = constraint.value_m - geometry.axis_x.dot(X.translation());
      break;
    case AxisConstraint::Kind::kYAlongAxis:
      shift = constraint.value_m - geometry.axis_y.dot(Y.translation());
      break;
  }
  X.translation() += shift * geometry.axis_x;
  Y.translation() += shift * geometry.axis_y;
}

}  // namespace handeye
