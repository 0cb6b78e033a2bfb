// Four-axis robots (SCARA, palletisers; issue 14): every robot rotation is about one axis k.
//
// What such data determine (Ulrich & Steger 2016, "Hand-eye calibration of SCARA robots using
// dual quaternions"): the rotation equations R_A R_X = R_X R_B fix R_X only up to a rotation about
// k, but the translation equations (R_A - I) t_X = R_X t_B - t_A fix that rotation too as soon as
// the screw axes of the motions are distinct lines (the robot translates between stops), and fix
// the translation of X orthogonal to k. X's translation along k is not determined: shifting X by
// h·k_X and Y by h·k_Y (the same physical direction in Y's parent frame) leaves every pose pair
// consistent. Eye-in-hand that is the camera's height on the flange against the target's height
// in the base frame; eye-to-hand the camera's height in the base frame against the target's offset
// on the flange. One of the two, measured by the integrator, completes X (AxisConstraint).
//
// Frames: k_X is in X's parent frame (the flange eye-in-hand, the base eye-to-hand), k_Y in Y's
// parent frame (the base eye-in-hand, the flange eye-to-hand), both unit, oriented as the same
// physical direction, with k_X's z component ≥ 0. Lengths in metres.
#pragma once

#include <span>

#include "solver/hand_eye.h"
#include "solver/motions.h"
#include "solver/status.h"

namespace handeye {

// A measured value that fixes the one translation four-axis data leave open.
struct AxisConstraint {
  enum class Kind {
    kNone,
    kXAlongAxis,  // k_X · t_X = value_m
    kYAlongAxis,  // k_Y · t_Y = value_m
  };
  Kind kind = Kind::kNone;
  double value_m = 0.0;
};

// The one rotation axis of the data and how far the robot translated orthogonal to it.
struct OneAxisGeometry {
  Eigen::Vector3d axis_x = Eigen::Vector3d::UnitZ();     // k in X's parent frame, z ≥ 0
  Eigen::Vector3d axis_y = Eigen::Vector3d::UnitZ();     // k in Y's parent frame
  Eigen::Vector3d axis_base = Eigen::Vector3d::UnitZ();  // k in the robot base frame
  // RMS spread (m) of the flange positions along the two principal directions of the plane
  // orthogonal to k, largest first; the second direction's unit vector in the base frame.
  double plane_spread_m[2] = {0.0, 0.0};
  Eigen::Vector3d weak_direction_base = Eigen::Vector3d::UnitX();
};

// k from the robot side of the motions (the rotation axes of A, in X's parent frame), weighted by
// rotation angle; motions rotating less than `min_angle_rad` are left out.
Eigen::Vector3d CommonRotationAxis(std::span<const Motion> motions, double min_angle_rad);

// The geometry of one-axis data: k from `usable` (the motions that pass the usability filter),
// the spread from the flange positions of `pairs`.
OneAxisGeometry AnalyseOneAxis(std::span<const Motion> usable, std::span<const PosePair> pairs,
                               Configuration configuration, double min_angle_rad);

// The reduced closed form: R_X fully and t_X orthogonal to k_X, with k_X · t_X = x_along_axis_m.
// `rotating` are the motions whose rotation axes are used (the usable ones); the translation
// equations use every motion in `motions` (pure translations fix the rotation about k best).
// kDegenerate when the translations cannot fix the rotation about k (the robot only turned about
// one fixed line).
Result<HandEyeEstimate> SolveOneAxis(std::span<const Motion> rotating,
                                     std::span<const Motion> motions, const Eigen::Vector3d& axis_x,
                                     double x_along_axis_m);

// Moves X along k_X and Y along k_Y by the same amount so that `constraint` holds (no-op for
// kNone). X and Y stay consistent with every pose pair.
void ApplyAxisConstraint(const OneAxisGeometry& geometry, const AxisConstraint& constraint, Pose& X,
                         Pose& Y);

// k_Y from k_X and the robot rotations: eye-in-hand R_G k_X (base frame), eye-to-hand R_Gᵀ k_X
// (flange frame), averaged over the stops.
Eigen::Vector3d AxisInYFrame(const Eigen::Vector3d& axis_x, std::span<const PosePair> pairs,
                             Configuration configuration);

}  // namespace handeye
