// Real data sets (physical robots) for the tests. The ETH ASL set (BSD-3-Clause) is in the
// repository: examples/ethz_sr300_eye_in_hand.json with its reference in tests/data, so its tests
// run in every clone. The GPL and unlicensed sets (ViSP Franka, UR5e) may not be copied into the
// repository: they are read from HANDEYE_SHARED_DATA (default ../shared/data beside the checkout)
// and their tests skip, saying so, where that folder is absent.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "matrix_json.h"
#include "solver/motions.h"

namespace handeye::testing {

struct RealSet {
  Configuration configuration = Configuration::kEyeInHand;
  std::vector<PosePair> pairs;
  Pose reference_X;  // a published (or independently computed) X, not ground truth
};

// Where the optional sets are: $HANDEYE_SHARED_DATA, else the build's default.
inline std::filesystem::path OptionalDataDir() {
  const char* dir = std::getenv("HANDEYE_SHARED_DATA");
  return dir != nullptr && *dir != '\0' ? std::filesystem::path(dir)
                                        : std::filesystem::path(HANDEYE_SHARED_DATA_DIR);
}

// The message of an optional set's skip: what is missing, why, and how to run it.
inline std::string OptionalSetSkip(const std::string& folder) {
  return "optional data set " + folder + " (not redistributable, so not in the repository) is " +
         "not under " + OptionalDataDir().string() + "; set HANDEYE_SHARED_DATA to run it";
}

// An optional set's <folder>/pairs.json ({configuration, robot_poses, camera_poses,
// reference_X}), or nothing when it is absent.
inline std::optional<RealSet> LoadOptionalSet(const std::string& folder) {
  std::ifstream file(OptionalDataDir() / folder / "pairs.json");
  if (!file) return std::nullopt;
  const nlohmann::json doc = nlohmann::json::parse(file);
  RealSet set;
  if (doc.at("configuration") == "eye_to_hand") set.configuration = Configuration::kEyeToHand;
  for (std::size_t k = 0; k < doc.at("robot_poses").size(); ++k) {
    set.pairs.push_back({PoseFromMatrixJson(doc["robot_poses"][k]),
                         PoseFromMatrixJson(doc["camera_poses"][k]), static_cast<int>(k)});
  }
  if (doc.at("reference_X").is_object())
    set.reference_X = PoseFromMatrixJson(doc["reference_X"].at("matrix"));
  return set;
}

// The bundled ETH set: the pairs of the example dataset document (matrices in metres) and the
// reference X of tests/data/ethz_sr300_reference.json.
inline RealSet LoadEthSet() {
  const std::filesystem::path data(HANDEYE_TEST_DATA_DIR);
  std::ifstream reference_file(data / "ethz_sr300_reference.json");
  const nlohmann::json reference = nlohmann::json::parse(reference_file);
  std::ifstream dataset_file(data / reference.at("dataset").get<std::string>());
  const nlohmann::json dataset = nlohmann::json::parse(dataset_file);
  RealSet set;
  const nlohmann::json& pairs = dataset.at("pairs");
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    set.pairs.push_back({PoseFromMatrixJson(pairs[k].at("robot").at("matrix")),
                         PoseFromMatrixJson(pairs[k].at("camera").at("matrix")),
                         static_cast<int>(k)});
  }
  set.reference_X = PoseFromMatrixJson(reference.at("reference_X").at("matrix"));
  return set;
}

}  // namespace handeye::testing
