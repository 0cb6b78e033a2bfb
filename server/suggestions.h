// Suggested stops and progress to the target for a stored session (issue 15): the latest solve's
// model (server/solved_model.h) turned into a ranking problem (solver/suggest.h), and the answer
// documents of GET/POST /v1/sessions/{id}/suggestions.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "server/guidance_settings.h"
#include "server/solved_model.h"
#include "solver/suggest.h"

namespace handeye::server {

// Candidates generated per request; for the "about N more stops" look-ahead (an estimate, in every
// status computation) fewer, and the most stops it looks ahead.
inline constexpr int kGeneratedCandidates = 600;
inline constexpr int kLookAheadCandidates = 200;
inline constexpr int kMaxStopsAhead = 60;

// The ranking problem of a solved model with the session's target.
SuggestProblem ProblemFor(const storage::Session& session, const SolvedModel& model,
                          const GuidanceSettings& settings);

// Progress to the target, for the session document.
struct GuidanceProgress {
  bool converged = false;
  int solve_stops = 0;            // stops of the latest solve
  std::optional<int> more_stops;  // estimated stops still needed (none: no target or no solve)
};
GuidanceProgress ComputeProgress(const storage::Session& session,
                                 const std::optional<SolvedModel>& model);

// The document of GET/POST .../suggestions. `candidates` are the controller's own robot poses
// (POST), else they are generated. Fails with a reason (409) when nothing can be suggested.
Result<nlohmann::json> SuggestionsDocument(const storage::Session& session,
                                           const std::optional<SolvedModel>& model,
                                           const std::vector<PosePair>& stops,
                                           const std::optional<std::vector<Pose>>& candidates,
                                           int count);

}  // namespace handeye::server
