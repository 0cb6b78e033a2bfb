#include "server/pair_refusals.h"

#include "server/http_util.h"

namespace handeye::server {

using nlohmann::json;

void WritePairConflict(httplib::Response& res, const storage::PairConflict& conflict,
                       const PairLocation& where, const PairLocation& earlier) {
  std::string place = "pair " + std::to_string(conflict.position) + " of the batch";
  if (where.contains("line")) place += " (line " + std::to_string(where["line"].get<int>()) + ")";
  const std::string message = "id '" + conflict.client_id + "' is taken: " + conflict.reason +
                              "; send a new id for a new stop";
  WriteProblem(res, Problem::kConflict,
               place + ": " + message + ". Nothing of the batch was stored.",
               json::array({{{"path", where.value("path", "") + "/id"}, {"message", message}}}));
  json problem = json::parse(res.body);
  problem["batch_index"] = conflict.position;
  problem["id"] = conflict.client_id;
  if (conflict.index >= 0) {
    problem["stored_index"] = conflict.index;
  } else {
    problem["earlier_batch_index"] = conflict.earlier_position;
    if (earlier.contains("line")) problem["earlier_line"] = earlier["line"];
  }
  if (where.contains("line")) problem["line"] = where["line"];
  res.set_content(problem.dump(-1, ' ', false, json::error_handler_t::replace), kProblemJson);
}

}  // namespace handeye::server
