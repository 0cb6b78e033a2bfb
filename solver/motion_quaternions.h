// Motions as sign-normalised unit dual quaternion pairs, and the paper's K block
// (docs/conventions.md "Quaternions and dual quaternions", "Motions"). Both dual-quaternion methods
// and Tsai–Lenz read motions through this.
#pragma once

#include <span>
#include <vector>

#include "solver/dual_quaternion.h"
#include "solver/motions.h"

namespace handeye {

// One motion A X = X B as dual quaternions â, b̂ with a consistent sign: for exact data a = q b q*,
// so a0 = b0 = cos(θ/2) and the real parts agree in sign.
struct MotionDualQuats {
  DualQuat a;  // robot side A
  DualQuat b;  // camera side B
};

// K(a, b) = L(a) - R(b): a ⊗ q - q ⊗ b = K(a, b) q.
Eigen::Matrix4d KMatrix(const QuatWxyz& a, const QuatWxyz& b);

// Sign normalisation (mandatory for both dual-quaternion methods): a0 >= 0 and b0 >= 0. Where a
// rotation is within 10° of 180° the scalar parts are ~0 and their signs say nothing; there b's
// sign is chosen so that q_X ⊗ b ⊗ conj(q_X) is closest to a, with q_X a sign-free rotation
// estimate (Park–Martin on the log maps).
std::vector<MotionDualQuats> NormalisedMotionDualQuats(std::span<const Motion> motions);

}  // namespace handeye
