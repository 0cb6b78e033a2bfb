// Pruning of old solve documents (issue 18): a session solved again and again (a controller
// streaming stops with auto-solve on) would keep every full calibration document - with per-pose
// rows, estimates and diagnostics - forever. After each stored solve, the one `keep` solves older
// is replaced by its summary (the fields the solve history lists, and "pruned": true); the latest
// calibration (the newest solve that is not stale) is never pruned.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "server/session_solver.h"
#include "storage/store.h"

namespace handeye::server {

// The summary that replaces a pruned document: X, Y, the counts, the method and norm, the
// duration and the residual summary (not the per-pose or per-motion rows), with "pruned": true.
nlohmann::json PrunedDocument(const nlohmann::json& calibration);
bool IsPrunedDocument(const nlohmann::json& calibration);

// After a solve of `session_id` was stored (outcome.calibration["solve_number"]): prunes the solve
// `keep` before it unless that is the latest calibration or already pruned. keep = 0: nothing is
// pruned. Errors are logged, not returned: pruning never fails a solve.
void PruneAfterSolve(storage::Store& store, const std::string& session_id,
                     const SolveOutcome& outcome, int keep);

}  // namespace handeye::server
