// A units check by the screw invariants of A X = X B (Chen 1991): A and B of one motion rotate by
// the same angle and translate by the same pitch d = u · t along their rotation axis u, whatever X
// is. So the median |d_robot / d_camera| is 1 when both sides use one length unit, and about 10,
// 100 or 1000 (or their inverses) when one side is in centimetres or millimetres and the other is
// not: a mistake that otherwise gives a confident, wrong X.
#pragma once

#include <span>
#include <string>

#include "solver/motions.h"

namespace handeye {

struct UnitsCheck {
  int motions = 0;            // motions rotating >= 5° whose pitch is measurable on both sides
  double median_ratio = 0.0;  // median |d_A / d_B| (robot over camera) over them; 0 if none
  std::string mistake;        // "" when consistent (or too few motions to tell), else why not
};

// Needs at least kMinUnitsCheckMotions motions rotating >= 5° whose pitch is at least 5 % of their
// translation on both sides (a pitch that small is noise, and its ratio says nothing).
constexpr int kMinUnitsCheckMotions = 3;
UnitsCheck CheckUnits(std::span<const Motion> motions);

}  // namespace handeye
