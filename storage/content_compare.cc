#include "storage/content_compare.h"

#include <sstream>

namespace handeye::storage {

double LargestDifference(const Pose& a, const Pose& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

bool SamePose(const Pose& a, const Pose& b) {
  return LargestDifference(a, b) <= kSamePoseTolerance;  // false for NaN
}

std::string ContentDifference(const Pose& robot_a, const Pose& camera_a, const Pose& robot_b,
                              const Pose& camera_b, bool b_excluded) {
  const double robot = LargestDifference(robot_a, robot_b);
  const double camera = LargestDifference(camera_a, camera_b);
  // Written so that a NaN difference counts as different.
  if (!(robot <= kSamePoseTolerance) || !(camera <= kSamePoseTolerance)) {
    return "a different pose (robot matrices differ by up to " + std::to_string(robot) +
           ", camera matrices by up to " + std::to_string(camera) + ")";
  }
  if (b_excluded) return "the same poses, but the stored pair is excluded";
  return "";
}

std::string TimeText(double t_s) {
  std::ostringstream text;
  text.precision(17);
  text << t_s;
  return text.str();
}

}  // namespace handeye::storage
