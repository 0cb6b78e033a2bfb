// Rigid transforms, rotations and Hamilton quaternions: the conventions every other module uses.
//
// - A pose `T_a_b` maps coordinates in frame b to frame a: p_a = T_a_b * p_b. Lengths in metres
//   inside the solver; units are converted at the API boundary.
// - Quaternions are Hamilton, stored scalar first as Eigen::Vector4d (w, x, y, z). A unit
//   quaternion and its negative are the same rotation.
// - Angles are radians unless a name says `_deg`.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace handeye {

using Pose = Eigen::Isometry3d;  // T_a_b, see above
using QuatWxyz = Eigen::Vector4d;

// Pose from a rotation matrix and a translation (metres).
Pose MakePose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);

// The skew matrix [v]x with [v]x w = v x w.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

// Unit quaternion (w, x, y, z) of a rotation matrix, with w >= 0.
QuatWxyz QuatFromRotation(const Eigen::Matrix3d& R);
// Rotation matrix of a quaternion (w, x, y, z); the quaternion is normalised first.
Eigen::Matrix3d RotationFromQuat(const QuatWxyz& q);

QuatWxyz QuatMultiply(const QuatWxyz& a, const QuatWxyz& b);  // a ⊗ b
QuatWxyz QuatConjugate(const QuatWxyz& q);
// a ⊗ q = QuatLeftMatrix(a) q;   q ⊗ b = QuatRightMatrix(b) q.
Eigen::Matrix4d QuatLeftMatrix(const QuatWxyz& a);
Eigen::Matrix4d QuatRightMatrix(const QuatWxyz& b);

// Rotation vector (unit axis * angle in rad, angle in [0, pi]) of a rotation matrix; accurate near
// 0 and near pi.
Eigen::Vector3d RotationVectorFromRotation(const Eigen::Matrix3d& R);
// Rotation matrix of a rotation vector (axis * angle, rad): Rodrigues' formula.
Eigen::Matrix3d RotationFromRotationVector(const Eigen::Vector3d& rotation_vector);

// Angle of a rotation in [0, pi] rad, accurate over the whole range.
double RotationAngle(const Eigen::Matrix3d& R);
// Angle of R_a R_bᵀ: the rotation distance between two rotations, rad.
double RotationDistance(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

// Nearest rotation matrix (Frobenius) to M, by SVD with det +1.
Eigen::Matrix3d ProjectToRotation(const Eigen::Matrix3d& M);

// True when M is orthonormal with det +1 within `tolerance` (max abs entry of MᵀM - I, |det - 1|).
// On false, `why` (if given) says which test failed and by how much.
bool IsRotationMatrix(const Eigen::Matrix3d& M, double tolerance, std::string* why = nullptr);

constexpr double kPi = 3.14159265358979323846;
constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace handeye
