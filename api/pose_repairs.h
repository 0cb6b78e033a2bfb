// What intake did to make slightly rounded poses rigid: a rotation matrix within the pose tolerance
// of orthonormal is replaced by its polar factor (the nearest rotation, by SVD), a quaternion
// within the tolerance of unit length is normalised. Controllers and camera SDKs print 3-6
// decimals, so their rotations are never exactly orthonormal; the repair is reported, never silent.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace handeye {

// The default pose tolerance: max |RᵀR - I| of a matrix, | |q| - 1 | of a quaternion.
constexpr double kDefaultPoseTolerance = 1e-3;

// Deviations up to this are floating-point rounding of full-precision data, not a repair.
constexpr double kNegligiblePoseDeviation = 1e-9;

struct PoseRepairs {
  int count = 0;               // poses whose rotation deviated by more than the negligible
  double max_deviation = 0.0;  // the largest deviation among them (unitless, as above)

  void Record(double deviation) {
    if (!(deviation > kNegligiblePoseDeviation)) return;
    ++count;
    if (deviation > max_deviation) max_deviation = deviation;
  }
  void Merge(const PoseRepairs& other) {
    count += other.count;
    if (other.max_deviation > max_deviation) max_deviation = other.max_deviation;
  }
};

// "3 poses were repaired onto the nearest rotation (largest deviation 1.03e-06: max |RᵀR - I| of a
// matrix, | |q| - 1 | of a quaternion)", or "" when none was.
std::string PoseRepairWarning(const PoseRepairs& repairs);

// {"count", "max_deviation"}: the diagnostics' "repaired_poses".
nlohmann::json PoseRepairsJson(const PoseRepairs& repairs);

}  // namespace handeye
