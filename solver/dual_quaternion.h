// Unit dual quaternions for rigid transforms (docs/conventions.md "Quaternions and dual
// quaternions").
//
// For (R, t): real part q = quat(R) (Hamilton, w first), dual part q' = 1/2 (0, t) ⊗ q.
// Back: t = 2 vec(q' ⊗ conj(q)). Then q·q' = 0 always holds.
#pragma once

#include "solver/geometry.h"

namespace handeye {

struct DualQuat {
  QuatWxyz real;  // rotation, unit
  QuatWxyz dual;  // 1/2 (0, t) ⊗ real

  DualQuat operator-() const { return {-real, -dual}; }
};

// Dual quaternion of a pose, with real.w >= 0.
DualQuat DualQuatFromPose(const Pose& T);
// Pose of a unit dual quaternion (real part normalised first).
Pose PoseFromDualQuat(const DualQuat& dq);

}  // namespace handeye
