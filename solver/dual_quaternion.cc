#include "solver/dual_quaternion.h"

namespace handeye {

DualQuat DualQuatFromPose(const Pose& T) {
  const QuatWxyz q = QuatFromRotation(T.linear());
  const QuatWxyz t_quat(0.0, T.translation().x(), T.translation().y(), T.translation().z());
  return {q, 0.5 * QuatMultiply(t_quat, q)};
}

Pose PoseFromDualQuat(const DualQuat& dq) {
  const double norm = dq.real.norm();
  const QuatWxyz q = dq.real / norm;
  const QuatWxyz q_dual = dq.dual / norm;
  const QuatWxyz t_quat = 2.0 * QuatMultiply(q_dual, QuatConjugate(q));
  return MakePose(RotationFromQuat(q), t_quat.tail<3>());
}

}  // namespace handeye
