// The intake repairs of a stored session: the store keeps each pair as received and its projected
// rotations, so what intake repaired is found again by re-reading the received pairs (with the
// session's units, server/solved_model.h's SessionUnits).
#pragma once

#include <vector>

#include "api/pose_repairs.h"
#include "api/units.h"
#include "storage/records.h"

namespace handeye::server {

// The repairs of the included pairs (excluded ones are not in any solve).
PoseRepairs StoredPoseRepairs(const std::vector<storage::PairRecord>& pairs, const Units& units);

}  // namespace handeye::server
