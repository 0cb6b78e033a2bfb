// Park–Martin 1994 rotation (docs/conventions.md "Methods") and the least-squares translation
// shared by the decoupled methods.
#pragma once

#include <span>

#include "solver/hand_eye.h"
#include "solver/motions.h"

namespace handeye {

// R_X from M = Σ β αᵀ (α = log R_A, β = log R_B): R_X = (MᵀM)^(-1/2) Mᵀ, computed as the polar
// factor V Uᵀ of M = U S Vᵀ with a det correction, which equals the formula when M has full rank
// and stays exact for two non-parallel motions (rank-2 M).
Eigen::Matrix3d ParkMartinRotation(std::span<const Motion> motions);

// A rotation estimate that does not depend on quaternion signs, for sign normalisation: Park–Martin
// over motions rotating less than 170° (whose log maps are unambiguous), or all motions when those
// alone do not fix the rotation.
Eigen::Matrix3d SignFreeRotationEstimate(std::span<const Motion> motions);

// t_X by linear least squares from (R_A - I) t_X = R_X t_B - t_A over all motions.
Eigen::Vector3d LeastSquaresTranslation(std::span<const Motion> motions,
                                        const Eigen::Matrix3d& R_X);

Result<HandEyeEstimate> SolveParkMartin(std::span<const Motion> motions);

}  // namespace handeye
