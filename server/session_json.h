// Sessions, pairs and solves as JSON (api.md "HTTP API"). Lives in server/ because it joins the
// API's JSON conventions to the store's records.
#pragma once

#include <nlohmann/json.hpp>

#include "server/drift.h"
#include "solver/degeneracy.h"
#include "solver/status.h"
#include "storage/records.h"

namespace handeye::server {

// The body of POST /v1/sessions: {"name", "configuration", "units"?, "pairing"?, "solver"?,
// "auto_solve"?}. Errors name the JSON path ("/solver/method").
Result<storage::SessionSpec> ParseSessionSpec(const nlohmann::json& body);

// The body of POST /v1/sessions/{id}/solve: {"method"?, "translation_norm"?, "refine"?}, with the
// session's settings as defaults.
Result<storage::SolverSettings> ParseSolveRequest(const nlohmann::json& body,
                                                  const storage::SolverSettings& defaults);

// What GET /v1/sessions/{id} adds to the stored session: counts and readiness.
struct SessionStatus {
  std::int64_t pose_count = 0;  // pairs stored, excluded ones included
  std::int64_t excluded_count = 0;
  Diagnostics diagnostics;      // of the included pairs; .ready / .reason = readiness
  nlohmann::json latest_solve;  // summary of the newest solve, or null
  Drift drift;                  // from the verifications of the newest solve
};

nlohmann::json SessionToJson(const storage::Session& session, const SessionStatus& status);

// One stored pair: {"index", "id", "robot", "camera", "excluded", "received_at", "canonical"}.
nlohmann::json PairToJson(const storage::PairRecord& pair);

// {"number", "trigger", "method", "created_at", "X", "residuals"} from a stored solve.
nlohmann::json SolveSummaryJson(const storage::SolveRecord& solve);

}  // namespace handeye::server
