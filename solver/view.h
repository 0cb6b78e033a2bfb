// Whether the camera sees the target (issue 15's `view` settings), for one camera pose
// C = T_cam_target. Angles in degrees, lengths in metres.
//   off-axis: angle between the camera's optical axis (+z of the camera frame) and the ray from
//             the camera to the target origin;
//   tilt:     angle between the lines of the optical axis and of the target's z axis (0–90°);
//   distance: from the camera to the target origin;
//   roll:     rotation of the target about the optical axis, relative to a reference stop.
#pragma once

#include <optional>
#include <random>
#include <span>

#include "solver/geometry.h"

namespace handeye {

struct ViewGeometry {
  double off_axis_deg = 0.0;
  double tilt_deg = 0.0;
  double distance_m = 0.0;
  double roll_deg = 0.0;  // of the target's x axis seen in the image plane, in (-180, 180]
};
ViewGeometry ViewOf(const Pose& T_cam_target);

struct ViewSettings {
  double max_off_axis_deg = 20.0;
  double max_tilt_deg = 40.0;
  // Distance range; unset: 0.8–1.25× the median distance of the stops (DistanceRange).
  std::optional<double> min_distance_m, max_distance_m;
  std::optional<double> max_roll_deg;  // relative to the first stop; unset: roll is free
};

// The flange position box in the base frame (metres).
struct Workspace {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

// The distance range of `view` with the defaults filled in from the stops' camera poses.
struct DistanceRange {
  double min_m = 0.0, max_m = 0.0;
};
DistanceRange ResolveDistance(const ViewSettings& view, std::span<const Pose> cameras);

// True when C keeps the target in view. `reference_roll_deg` is the first stop's roll (used only
// with view.max_roll_deg).
bool InView(const Pose& T_cam_target, const ViewSettings& view, const DistanceRange& distance,
            double reference_roll_deg);

bool InWorkspace(const Pose& T_base_flange, const Workspace& workspace);

// Which way the target's z axis points in the camera frame at a stop (+1: along the optical axis,
// away from the camera, as OpenCV's boards; -1: towards it).
int TargetZSign(const Pose& T_cam_target);

// A random T_cam_target inside `view` (off-axis and tilt uniform over their cones, distance
// uniform in the range, roll uniform, within max_roll_deg of `reference_roll_deg` when set), the
// target's z axis on the side `z_sign` says. Distribution, not search: check InView when exactness
// at the edges matters.
Pose SampleView(const ViewSettings& view, const DistanceRange& distance, double reference_roll_deg,
                int z_sign, std::mt19937_64& rng);

}  // namespace handeye
