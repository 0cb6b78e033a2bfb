// A reader for the ETH ASL pose-stream CSVs (tests/data/ethz_raw): one sample per line,
// `t, x, y, z, qx, qy, qz, qw` (seconds, metres, a unit quaternion scalar last, as ROS writes it).
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "solver/geometry.h"
#include "solver/timed_pose.h"

namespace handeye::testing {

inline std::vector<TimedPose> ReadPoseStreamCsv(const std::filesystem::path& path) {
  std::vector<TimedPose> stream;
  std::ifstream file(path);
  std::string line;
  while (std::getline(file, line)) {
    if (line.empty()) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    double t = 0, x = 0, y = 0, z = 0, qx = 0, qy = 0, qz = 0, qw = 0;
    if (!(fields >> t >> x >> y >> z >> qx >> qy >> qz >> qw)) continue;
    stream.push_back(
        {t, MakePose(RotationFromQuat(QuatWxyz(qw, qx, qy, qz)), Eigen::Vector3d(x, y, z))});
  }
  return stream;
}

}  // namespace handeye::testing
