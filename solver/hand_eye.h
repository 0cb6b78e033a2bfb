// The estimate every hand-eye method returns, and the methods' options.
#pragma once

#include <limits>
#include <span>

#include "solver/geometry.h"
#include "solver/motions.h"
#include "solver/status.h"

namespace handeye {

enum class Method {
  kIdq,         // improved dual quaternion (the paper's method), docs/conventions.md "Methods"
  kCdq,         // Daniilidis 1999, section 3
  kTsaiLenz,    // Tsai–Lenz 1989, the paper's "linear decoupled" baseline (LCM)
  kParkMartin,  // Park–Martin 1994
};

enum class TranslationNorm {
  kLinf,  // the paper's infinity-norm step (exact LP)
  kL2,    // least squares under the same constraint
};

struct HandEyeEstimate {
  Pose X = Pose::Identity();
  // IDQ only: the optimal value of the translation step (L∞: max |L q' - c|; L2: RMS of L q' - c).
  double tau = std::numeric_limits<double>::quiet_NaN();
};

// The names of solver/setting_names.h: "idq", "cdq", "tsai", "park"; "linf", "l2".
const char* MethodName(Method method);
const char* NormName(TranslationNorm norm);

}  // namespace handeye
