#include "server/stored_repairs.h"

#include <limits>
#include <nlohmann/json.hpp>

#include "api/dataset_json.h"

namespace handeye::server {

PoseRepairs StoredPoseRepairs(const std::vector<storage::PairRecord>& pairs, const Units& units) {
  // Every stored pair passed intake; an unbounded tolerance re-reads it whatever the tolerance
  // was then.
  PoseParseOptions options;
  options.tolerance = std::numeric_limits<double>::infinity();
  PoseRepairs repairs;
  for (const storage::PairRecord& pair : pairs) {
    if (pair.excluded) continue;
    // Only matrices and quaternions (ABB's included) are ever repaired: other forms need no parse.
    const std::string& text = pair.received_json;
    if (text.find("matrix") == std::string::npos && text.find("quaternion") == std::string::npos &&
        text.find("abb") == std::string::npos) {
      continue;
    }
    const nlohmann::json received = nlohmann::json::parse(pair.received_json, nullptr, false);
    if (received.is_discarded()) continue;
    ParsePairJson(received, units, "", 0, nullptr, options, &repairs);
  }
  return repairs;
}

}  // namespace handeye::server
