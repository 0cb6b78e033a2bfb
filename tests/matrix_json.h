// A 4x4 row-major JSON matrix (`[[r00, r01, r02, tx], ...]`) as a Pose: the form of the calibration
// document's X and Y, of stored canonical poses and of the real data sets' pairs.json.
#pragma once

#include <nlohmann/json.hpp>

#include "solver/geometry.h"

namespace handeye::testing {

// The translation stays in the document's length unit; the last row is taken as [0, 0, 0, 1].
inline Pose PoseFromMatrixJson(const nlohmann::json& matrix) {
  Pose T = Pose::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = matrix.at(r).at(c).get<double>();
  return T;
}

}  // namespace handeye::testing
