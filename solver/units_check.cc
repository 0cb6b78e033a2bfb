#include "solver/units_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace handeye {
namespace {

constexpr double kMinRotationRad = DegToRad(5.0);
// A pitch below this fraction of its motion's translation is dominated by noise. The fraction is
// unitless, so a unit mistake (both scaled alike) does not change which motions qualify.
constexpr double kMinPitchFraction = 0.05;
constexpr double kFactorTolerance = 1.5;  // "within a factor 1.5 of 10, 100 or 1000"

// The pitch u · t of a rigid motion about its rotation axis u, in the motion's length unit.
double Pitch(const Pose& T) {
  const Eigen::Vector3d axis = RotationVectorFromRotation(T.linear()).normalized();
  return axis.dot(T.translation());
}

bool Qualifies(const Pose& T, double pitch) {
  return std::abs(pitch) >= kMinPitchFraction * T.translation().norm() && std::abs(pitch) > 0;
}

// The unit names a ratio of `factor` suggests: the larger and the smaller unit.
struct UnitPair {
  double factor;
  const char* small;
  const char* large;
};
constexpr UnitPair kUnitPairs[] = {{1000.0, "millimetres", "metres"},
                                   {100.0, "centimetres", "metres"},
                                   {10.0, "millimetres", "centimetres"}};

bool WithinFactor(double value, double target) {
  return value >= target / kFactorTolerance && value <= target * kFactorTolerance;
}

}  // namespace

UnitsCheck CheckUnits(std::span<const Motion> motions) {
  std::vector<double> ratios;
  for (const Motion& m : motions) {
    if (RotationAngle(m.A.linear()) < kMinRotationRad) continue;
    if (RotationAngle(m.B.linear()) < kMinRotationRad) continue;
    const double pitch_a = Pitch(m.A), pitch_b = Pitch(m.B);
    if (!Qualifies(m.A, pitch_a) || !Qualifies(m.B, pitch_b)) continue;
    ratios.push_back(std::abs(pitch_a / pitch_b));
  }
  UnitsCheck check;
  check.motions = static_cast<int>(ratios.size());
  if (ratios.empty()) return check;
  const auto middle = ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2);
  std::nth_element(ratios.begin(), middle, ratios.end());
  check.median_ratio = *middle;
  if (check.motions < kMinUnitsCheckMotions) return check;
  for (const UnitPair& units : kUnitPairs) {
    const bool robot_larger = WithinFactor(check.median_ratio, units.factor);
    if (!robot_larger && !WithinFactor(check.median_ratio, 1.0 / units.factor)) continue;
    char figures[160];
    std::snprintf(figures, sizeof figures,
                  " (median screw pitch ratio robot/camera %.3g over %d motions rotating at least "
                  "5°; it is 1 when both sides use one unit)",
                  check.median_ratio, check.motions);
    check.mistake = std::string(robot_larger ? "robot" : "camera") + " translations look like " +
                    units.small + " while the " + (robot_larger ? "camera" : "robot") + "'s are " +
                    units.large +
                    ": declare units.length, or length_unit on the poses of one side" + figures;
    break;
  }
  return check;
}

}  // namespace handeye
