// Tsai–Lenz 1989: rotation from the modified Rodrigues vectors P = 2 sin(θ/2) n of each motion,
// [P_A + P_B]x x = P_B - P_A in least squares, P_X = 2x / sqrt(1 + |x|²); then t_X by least squares
// from (R_A - I) t_X = R_X t_B - t_A. The paper's "linear decoupled" baseline (LCM) and OpenCV's
// default. Reads P from the sign-normalised quaternions, so rotations near 180° stay consistent.
#pragma once

#include <span>

#include "solver/hand_eye.h"
#include "solver/motions.h"

namespace handeye {

Result<HandEyeEstimate> SolveTsaiLenz(std::span<const Motion> motions);

}  // namespace handeye
