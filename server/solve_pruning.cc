#include "server/solve_pruning.h"

#include <spdlog/spdlog.h>

#include "server/session_json.h"

namespace handeye::server {

using nlohmann::json;

json PrunedDocument(const json& calibration) {
  json summary = {{"pruned", true}};
  const auto keep = [&](const char* key) {
    if (calibration.contains(key)) summary[key] = calibration[key];
  };
  for (const char* key : kSolveSummaryFields) keep(key);  // the solve history lists the same
  for (const char* key :
       {"Y", "configuration", "method", "pairing", "motion_count", "refined", "solve_number"}) {
    keep(key);
  }
  // Every residual summary (kSolveSummaryResidualFields among them), none of the rows.
  if (calibration.contains("residuals") && calibration["residuals"].is_object()) {
    for (const auto& [key, value] : calibration["residuals"].items()) {
      if (!value.is_array()) summary["residuals"][key] = value;  // the rows are arrays
    }
  }
  return summary;
}

bool IsPrunedDocument(const json& calibration) {
  return calibration.is_object() && calibration.value("pruned", false);
}

void PruneAfterSolve(storage::Store& store, const std::string& session_id,
                     const SolveOutcome& outcome, int keep) {
  if (keep <= 0 || !outcome.calibration.contains("solve_number")) return;
  const auto new_number = outcome.calibration["solve_number"].get<std::int64_t>();
  if (new_number <= keep) return;
  const std::int64_t number = new_number - keep;
  // A solve that is not stale is the latest calibration itself; only after a stale one can an
  // older solve still be the one served (reading it costs a whole document).
  if (outcome.stale) {
    auto latest = store.LatestSolve(session_id);
    if (!latest) {
      spdlog::warn("session {}: solve {} not pruned: {}", session_id, number,
                   latest.status().ToString());
      return;
    }
    if (*latest && (*latest)->number == number) return;  // the served calibration
  }
  auto solve = store.GetSolve(session_id, number);
  if (!solve) {
    if (!solve.status().IsNotFound()) {
      spdlog::warn("session {}: solve {} not pruned: {}", session_id, number,
                   solve.status().ToString());
    }
    return;
  }
  const json document = json::parse(solve->calibration_json, nullptr, false);
  if (document.is_discarded() || IsPrunedDocument(document)) return;
  const storage::Status replaced = store.ReplaceSolveDocument(
      session_id, number,
      PrunedDocument(document).dump(-1, ' ', false, json::error_handler_t::replace));
  if (!replaced.ok()) {
    spdlog::warn("session {}: solve {} not pruned: {}", session_id, number, replaced.ToString());
  }
}

}  // namespace handeye::server
