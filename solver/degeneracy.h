// When a solve is possible (algorithms.md section 5): the usability filter and the diagnostics
// that say, in words a person can act on, what motion is missing.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "solver/motions.h"

namespace handeye {

struct UsabilityThresholds {
  double min_rotation_deg = 5.0;     // motions rotating less carry no rotation information
  double min_axis_angle_deg = 10.0;  // at least two usable motions whose axes differ this much
};

struct Diagnostics {
  bool ready = false;
  std::string reason;  // why not ready (empty when ready)
  int motion_count = 0;
  int usable_motion_count = 0;
  double conditioning = 0.0;         // σ3/σ1 of the stacked K of the usable motions (unit-free)
  double max_axis_angle_deg = 0.0;   // widest angle between two usable motions' rotation axes
  double translation_rank_sv = 0.0;  // smallest singular value of the stacked (R_A - I)
  std::vector<std::string> warnings;
};

// Motions whose robot and camera rotation angles both reach `min_rotation_deg`.
std::vector<Motion> UsableMotions(std::span<const Motion> motions,
                                  const UsabilityThresholds& thresholds);

// Diagnoses the usable motions (already filtered); `motion_count` is the count before filtering
// and `pose_count` the number of stops.
Diagnostics Diagnose(std::span<const Motion> usable, int motion_count, int pose_count,
                     const UsabilityThresholds& thresholds);

}  // namespace handeye
