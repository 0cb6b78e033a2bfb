// When a solve is possible (docs/conventions.md "When a solve is possible"): the usability filter
// and the diagnostics that say, in words a person can act on, what motion is missing.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "solver/four_axis.h"
#include "solver/motions.h"

namespace handeye {

struct UsabilityThresholds {
  double min_rotation_deg = 5.0;     // motions rotating less carry no rotation information
  double min_axis_angle_deg = 10.0;  // at least two usable motions whose axes differ this much
  // Four-axis data (all axes within min_axis_angle_deg): the flange positions must spread at least
  // this much (RMS, m) along their second principal direction orthogonal to the rotation axis...
  double min_plane_spread_m = 0.005;
  // ...and at least this fraction of their spread along the first.
  double min_plane_spread_ratio = 0.05;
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
  // Ready in four-axis mode (solver/four_axis.h): every usable motion rotates about one axis and
  // the robot translated in two directions orthogonal to it; X is determined except its
  // translation along that axis. `one_axis_geometry` is set whenever the axes are all within
  // min_axis_angle_deg (ready or not).
  bool one_axis = false;
  OneAxisGeometry one_axis_geometry;
};

// Motions whose robot and camera rotation angles both reach `min_rotation_deg`.
std::vector<Motion> UsableMotions(std::span<const Motion> motions,
                                  const UsabilityThresholds& thresholds);

// Diagnoses the usable motions (already filtered); `motion_count` is the count before filtering
// and `pose_count` the number of stops.
Diagnostics Diagnose(std::span<const Motion> usable, int motion_count, int pose_count,
                     const UsabilityThresholds& thresholds);

// Diagnose, then the four-axis assessment for data whose usable motions all rotate about one
// axis: ready in four-axis mode (one_axis) when at least two motions rotate and the flange
// positions span the plane orthogonal to the axis, else a reason that says which way to move.
// What Calibrate and the daemon's readiness use.
Diagnostics DiagnosePairs(std::span<const PosePair> pairs, std::span<const Motion> usable,
                          int motion_count, Configuration configuration,
                          const UsabilityThresholds& thresholds);

}  // namespace handeye
