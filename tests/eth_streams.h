// The ETH ASL robot arm's raw recording (Furrer et al., FSR 2017; BSD-3-Clause, in tests/data/
// ethz_raw with its licence): the robot's T_base_hinge (the flange) at about 50 Hz and the IR
// camera's pose at about 30 Hz on its own clock. Rows are `t, x, y, z, qx, qy, qz, qw` (seconds,
// metres, Hamilton quaternion with w last). The camera file holds T_target_cam, the camera's pose
// in the target frame; its inverse is T_cam_target.
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "matrix_json.h"
#include "solver/stream.h"

namespace handeye::testing {

inline std::vector<TimedPose> ReadEthCsv(const std::string& path, bool invert) {
  std::vector<TimedPose> samples;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    double t = 0, x = 0, y = 0, z = 0, qx = 0, qy = 0, qz = 0, qw = 0;
    if (!(fields >> t >> x >> y >> z >> qx >> qy >> qz >> qw)) continue;
    const Pose T = MakePose(Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix(),
                            Eigen::Vector3d(x, y, z));
    samples.push_back({t, invert ? Pose(T.inverse()) : T});
  }
  return samples;
}

struct EthStreams {
  std::vector<TimedPose> robot;   // T_base_flange
  std::vector<TimedPose> camera;  // T_cam_target
};

inline EthStreams LoadEthStreams() {
  const std::string dir = std::string(HANDEYE_TEST_DATA_DIR) + "/ethz_raw/";
  return {ReadEthCsv(dir + "robot_arm_complete_bag_color_and_ir_base_link_sr300_hinge.csv", false),
          ReadEthCsv(dir + "robot_arm_complete_bag_color_and_ir_target_ir.csv", true)};
}

// The Park–Martin X of the set's 169 synchronised pairs (tests/data/ethz_sr300_reference.json).
inline Pose EthReferenceX() {
  std::ifstream in(std::string(HANDEYE_TEST_DATA_DIR) + "/ethz_sr300_reference.json");
  const nlohmann::json doc = nlohmann::json::parse(in);
  return PoseFromMatrixJson(doc["reference_X"]["matrix"]);
}

}  // namespace handeye::testing
