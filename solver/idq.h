// IDQ: the improved dual-quaternion method of the source paper (docs/conventions.md "Methods").
//
//   1. Real part: q = the unit vector minimising |L q|, L = [K(a_i, b_i)] stacked (4n x 4, scalar
//      parts included): the right singular vector of its smallest singular value.
//   2. Dual part: from K(a_i, b_i) q' = -K(a'_i, b'_i) q, i.e. L q' = c with c = -L' q, under
//      q·q' = 0. L∞ (the paper's "Algorithm 1", solved exactly as one LP) or L2.
//   3. t = 2 vec(q' ⊗ conj(q)), R = R(q).
#pragma once

#include <span>

#include "solver/hand_eye.h"
#include "solver/motion_quaternions.h"

namespace handeye {

// The real part q (w >= 0) and, for diagnostics, the singular values of the stacked L (decreasing).
struct IdqRotation {
  QuatWxyz q;
  Eigen::Vector4d singular_values;
};
IdqRotation IdqRealPart(std::span<const MotionDualQuats> motions);

// Step 2's linear system for a given q, with the constraint eliminated: q' = Z y (Z a 4x3
// orthonormal basis of q's complement) and the rows L Z y = c, c = -L' q (4 per motion).
struct IdqTranslationSystem {
  Eigen::Matrix<double, 4, 3> Z;
  Eigen::MatrixXd LZ;
  Eigen::VectorXd c;
};
IdqTranslationSystem BuildIdqTranslationSystem(std::span<const MotionDualQuats> motions,
                                               const QuatWxyz& q);

// The dual part q' for a given q, and its L∞ residual τ = max |L q' - c|.
struct IdqDualPart {
  QuatWxyz q_dual;
  double tau = 0.0;
};
Result<IdqDualPart> IdqDualPartFor(std::span<const MotionDualQuats> motions, const QuatWxyz& q,
                                   TranslationNorm norm);

// The whole method. `estimate.tau` is the L∞ value of step 2 at the returned q'.
Result<HandEyeEstimate> SolveIdq(std::span<const Motion> motions, TranslationNorm norm);

}  // namespace handeye
