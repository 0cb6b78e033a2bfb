// Sessions, pairs and solves as JSON (api/openapi.yaml). Lives in server/ because it joins the
// API's JSON conventions to the store's records.
#pragma once

#include <array>
#include <nlohmann/json.hpp>

#include "api/frames.h"
#include "api/noise_json.h"
#include "api/pose_repairs.h"
#include "server/drift.h"
#include "solver/degeneracy.h"
#include "solver/four_axis.h"
#include "solver/status.h"
#include "storage/records.h"

namespace handeye::server {

// The body of POST /v1/sessions: {"name", "configuration", "units"?, "pairing"?, "solver"?,
// "auto_solve"?, "constraints"?}. Errors name the JSON path ("/solver/method"). The constraints
// (api/constraints_json.h, in the session's length unit) are kept in the solver settings'
// options_json as {"constraints": {...}}.
Result<storage::SessionSpec> ParseSessionSpec(const nlohmann::json& body);

// The body of POST /v1/sessions/{id}/solve: {"method"?, "translation_norm"?, "refine"?, "noise"?,
// "constraints"?}, with the session's settings as defaults; `length_unit` is the session's.
Result<storage::SolverSettings> ParseSolveRequest(const nlohmann::json& body,
                                                  const storage::SolverSettings& defaults,
                                                  LengthUnit length_unit = LengthUnit::kMetre);

// The constraints kept in `settings` ({} when none), as the client gave them, and as the solver's
// AxisConstraint (metres) for a session in `length_unit`.
nlohmann::json ConstraintsJsonOf(const storage::SolverSettings& settings);
AxisConstraint ConstraintOf(const storage::SolverSettings& settings, LengthUnit length_unit);

// The noise setting kept in SolverSettings::options_json ({"noise": ...}, lengths in the session's
// unit; "auto" when absent), read in `unit`.
NoiseSpec SolverNoise(const storage::SolverSettings& settings, LengthUnit unit);

// What GET /v1/sessions/{id} adds to the stored session: counts and readiness.
struct SessionStatus {
  std::int64_t pose_count = 0;  // pairs stored, excluded ones included
  std::int64_t excluded_count = 0;
  Diagnostics diagnostics;      // of the included pairs; .ready / .reason = readiness
  PoseRepairs repairs;          // of the included pairs at intake
  nlohmann::json latest_solve;  // summary of the newest solve, or null
  Drift drift;                  // from the verifications of the newest solve
  // Progress to the session's target (issue 15): converged, and the stops still needed.
  bool converged = false;
  int solve_stops = 0;
  std::optional<int> more_stops;
};

nlohmann::json SessionToJson(const storage::Session& session, const SessionStatus& status);

// The session's frame names (for exports), kept as "frames" in its free-form solver options;
// the defaults when none were given.
Frames SessionFrames(const storage::Session& session);

// One stored pair: {"index", "id", "robot", "camera", "excluded", "received_at", "canonical"}.
nlohmann::json PairToJson(const storage::PairRecord& pair);

// The fields of a stored calibration document that its summary in the solve history repeats: at
// the top level, and in "residuals". A pruned document keeps at least these (solve_pruning.h).
inline constexpr std::array<const char*, 5> kSolveSummaryFields = {
    "X", "pose_count", "motions_used", "translation_norm", "duration_ms"};
inline constexpr std::array<const char*, 5> kSolveSummaryResidualFields = {
    "rotation_deg", "translation", "pose_rotation_deg", "pose_translation", "linf"};

// {"number", "trigger", "method", "created_at", "read_revision", "stale"} and the document's
// kSolveSummaryFields from a stored solve.
nlohmann::json SolveSummaryJson(const storage::SolveRecord& solve);

}  // namespace handeye::server
