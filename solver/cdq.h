// CDQ: Daniilidis 1999, "Hand-eye calibration using dual quaternions" (IJRR 18(3));
// docs/conventions.md "Methods". Per motion the 6x8 block
//     S_i = [[av-bv,   [av+bv]x,   0,     0       ],
//            [a'v-b'v, [a'v+b'v]x, av-bv, [av+bv]x]]
// on the unknown (q0, qv, q'0, q'v); the solution lies in the span of the last two right singular
// vectors of the stacked S, fixed by |q| = 1 and q·q' = 0.
#pragma once

#include <span>

#include "solver/hand_eye.h"
#include "solver/motions.h"

namespace handeye {

Result<HandEyeEstimate> SolveCdq(std::span<const Motion> motions);

}  // namespace handeye
