// Residuals of an estimate of X (docs/conventions.md "Residuals"): per motion, per pose, and
// summaries. Rotations in degrees, lengths in metres (the API converts to the session's unit).
#pragma once

#include <span>
#include <vector>

#include "solver/geometry.h"
#include "solver/motions.h"

namespace handeye {

struct Summary {
  double rms = 0.0;
  double mean = 0.0;
  double max = 0.0;
};

Summary Summarize(std::span<const double> values);

struct MotionResidual {
  int i = 0;  // arrival indices of the two stops
  int j = 0;
  double rotation_deg = 0.0;   // angle of (R_A R_X)(R_X R_B)ᵀ
  double translation_m = 0.0;  // |(R_A t_X + t_A) - (R_X t_B + t_X)|
};

struct PoseResidual {
  int index = 0;               // arrival index
  double rotation_deg = 0.0;   // angle between Y_i and the mean Ŷ
  double translation_m = 0.0;  // distance between Y_i's and Ŷ's translations
  bool outlier = false;        // far outside the others (robust scale), a stop worth checking
};

struct ResidualSummary {
  Summary motion_rotation_deg;
  Summary motion_translation_m;
  Summary pose_rotation_deg;
  Summary pose_translation_m;
};

struct Residuals {
  std::vector<MotionResidual> per_motion;
  std::vector<PoseResidual> per_pose;
  ResidualSummary summary;
};

// Motion residuals of X on the given motions; `pairs` supplies the arrival indices (motion.i, .j
// index into it).
std::vector<MotionResidual> MotionResiduals(std::span<const Motion> motions,
                                            std::span<const PosePair> pairs, const Pose& X);

// Ŷ: the mean of Y_i = ConstantTransformFor(pair_i, X): rotation by the chordal L2 mean projected
// onto SO(3), translation by the mean.
Pose MeanConstantTransform(std::span<const PosePair> pairs, const Pose& X,
                           Configuration configuration);

// Per-pose residuals against Ŷ, with outlier flags.
std::vector<PoseResidual> PoseResiduals(std::span<const PosePair> pairs, const Pose& X,
                                        const Pose& Y, Configuration configuration);

// All of the above for one estimate.
Residuals ComputeResiduals(std::span<const Motion> motions, std::span<const PosePair> pairs,
                           const Pose& X, const Pose& Y, Configuration configuration);

ResidualSummary Summarize(const Residuals& residuals);

}  // namespace handeye
