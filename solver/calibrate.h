// The whole calibration of one data set: motions, usability filter, diagnostics, the chosen method,
// Y and residuals. This is what `handeye solve` and the daemon call.
#pragma once

#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "solver/degeneracy.h"
#include "solver/hand_eye.h"
#include "solver/motion_selection.h"
#include "solver/motions.h"
#include "solver/refine.h"
#include "solver/residuals.h"
#include "solver/status.h"

namespace handeye {

struct CalibrationOptions {
  Configuration configuration = Configuration::kEyeInHand;
  Pairing pairing = Pairing::kAll;
  Method method = Method::kIdq;
  TranslationNorm translation_norm = TranslationNorm::kLinf;
  UsabilityThresholds thresholds;
  // All-pairs pairing forms every i < j pair up to this many stops and, beyond, the informative
  // selection of solver/motion_selection.h (at most kPartnersPerStop motions per stop): all pairs
  // grow quadratically with the stops. The CLI and the daemon both keep the default.
  std::size_t all_pairs_max_stops = kAllPairsMaxStops;
  // Maximum-likelihood refinement of the closed form over the absolute poses (solver/refine.h):
  // robust stage, outlier flags, uncertainty. Its X is then the one served; the closed form stays
  // in `estimates`. When the refinement fails, the closed form is served with a warning.
  bool refine = true;
  RefineOptions refinement;
  // Four-axis data only (solver/four_axis.h): the measured translation along the rotation axis that
  // completes X. Ignored, with a warning, when the data determine X by themselves.
  AxisConstraint axis_constraint;
};

// The motions Calibrate forms from `pairs` under `options` (pairing, all_pairs_max_stops), before
// the usability filter; the daemon's readiness check forms the same.
std::vector<Motion> CalibrationMotions(std::span<const PosePair> pairs,
                                       const CalibrationOptions& options);

// One method's X with the summary of its residuals (the "estimates" of the calibration document).
struct StageEstimate {
  Pose X = Pose::Identity();
  ResidualSummary residuals;
};

// What the data determine of X (issue 14). Six-axis data: complete. Four-axis data (one_axis):
// complete only with a constraint; without one, X's translation along geometry.axis_x is set to 0.
struct Observability {
  bool complete = true;
  bool one_axis = false;
  OneAxisGeometry geometry;   // when one_axis
  AxisConstraint constraint;  // the constraint applied (kNone: none)
};

struct Calibration {
  CalibrationOptions options;
  int pose_count = 0;
  int motion_count = 0;
  int motions_used = 0;
  HandEyeEstimate estimate;   // X (and τ for IDQ)
  Pose Y = Pose::Identity();  // eye-in-hand T_base_target, eye-to-hand T_flange_target
  Residuals residuals;
  Diagnostics diagnostics;
  Observability observability;
  std::map<std::string, StageEstimate> estimates;  // keyed by stage name, e.g. "idq", "refined"
  // Set when the refinement ran and succeeded: `estimate.X` and `Y` are then the refined ones, the
  // per-pose outlier flags are the refinement's (and flagged stops are left out of X).
  std::optional<Refinement> refinement;
  double duration_ms = 0.0;
};

// Fails with kDegenerate (and the diagnostics' reason) when the usable motions cannot determine X,
// with kInconsistent when the screw pitches say a side's length unit is wrong (units_check.h).
Result<Calibration> Calibrate(std::span<const PosePair> pairs, const CalibrationOptions& options);

// Runs one method on already formed, already filtered motions.
Result<HandEyeEstimate> SolveHandEye(std::span<const Motion> motions, Method method,
                                     TranslationNorm translation_norm);

}  // namespace handeye
