#include "solver/motion_quaternions.h"

#include <cmath>

#include "solver/park_martin.h"

namespace handeye {

namespace {

// Below this |scalar part| (rotations above 170°) the sign of a quaternion's scalar part is noise.
const double kAmbiguousScalar = std::cos(DegToRad(85.0));

bool IsAmbiguous(const MotionDualQuats& m) {
  return std::abs(m.a.real(0)) < kAmbiguousScalar || std::abs(m.b.real(0)) < kAmbiguousScalar;
}

}  // namespace

Eigen::Matrix4d KMatrix(const QuatWxyz& a, const QuatWxyz& b) {
  return QuatLeftMatrix(a) - QuatRightMatrix(b);
}

std::vector<MotionDualQuats> NormalisedMotionDualQuats(std::span<const Motion> motions) {
  std::vector<MotionDualQuats> out;
  out.reserve(motions.size());
  bool any_ambiguous = false;
  for (const Motion& m : motions) {
    // DualQuatFromPose already returns real.w >= 0.
    out.push_back({DualQuatFromPose(m.A), DualQuatFromPose(m.B)});
    any_ambiguous = any_ambiguous || IsAmbiguous(out.back());
  }
  if (!any_ambiguous) return out;

  const QuatWxyz q_X = QuatFromRotation(SignFreeRotationEstimate(motions));
  for (MotionDualQuats& m : out) {
    if (!IsAmbiguous(m)) continue;
    const QuatWxyz a_predicted = QuatMultiply(QuatMultiply(q_X, m.b.real), QuatConjugate(q_X));
    if (a_predicted.dot(m.a.real) < 0.0) m.b = -m.b;
  }
  return out;
}

}  // namespace handeye
