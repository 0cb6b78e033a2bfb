// What guidance works from (issue 15): the latest solve's X and Y, the stops it was solved on
// (outliers left out) and their Gauss–Newton information with the noise model, read back from the
// stored calibration document and pairs.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "api/units.h"
#include "solver/pose_information.h"
#include "storage/store.h"

namespace handeye::server {

struct SolvedModel {
  std::int64_t solve_number = 0;
  Pose X = Pose::Identity();
  Pose Y = Pose::Identity();
  std::vector<PosePair> pairs;          // the solve's stops without its outliers
  NoiseModel noise;                     // σ before the scale
  Information information;              // of `pairs` at (X, Y)
  std::optional<Matrix12d> covariance;  // of (X, Y), scaled
  // The calibration's reported 1σ totals of X (rad, m), when it has an uncertainty.
  std::optional<double> reported_rotation_rad, reported_translation_m;
};

// The model of the latest solve, std::nullopt when there is none, or the storage failure.
storage::StoreResult<std::optional<SolvedModel>> LoadSolvedModel(storage::Store& store,
                                                                 const storage::Session& session);

// A pose of a stored document ({"matrix": 4x4 rows, translations in units of `metres_per` metres})
// in metres; std::nullopt when it has no 4x4 matrix of numbers.
std::optional<Pose> StoredPose(const nlohmann::json& pose, double metres_per);

// The session's units, and metres in one of its length unit.
Units SessionUnits(const storage::Session& session);
double SessionMetresPer(const storage::Session& session);

}  // namespace handeye::server
