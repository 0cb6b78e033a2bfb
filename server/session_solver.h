// Solving a stored session: stored pairs -> solver input -> calibration document, and the state
// the session moves to. Shared by POST .../solve and the background scheduler.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api/pose_repairs.h"
#include "server/warm_starts.h"
#include "solver/calibrate.h"
#include "storage/records.h"
#include "storage/store.h"

namespace handeye::server {

// The included pairs in arrival order (PosePair::index = stored index) and every pair's client id
// by index ("" when none).
struct SolverInput {
  std::vector<PosePair> pairs;
  std::vector<std::string> ids;
  std::int64_t excluded = 0;
  PoseRepairs repairs;  // of the included pairs at intake (server/stored_repairs.h)
};
SolverInput ToSolverInput(const std::vector<storage::PairRecord>& records);

// The solver's options for a stored session. (A stored setting the program does not know fails the
// session's read, storage/records.h: there is none here to default.)
CalibrationOptions OptionsFor(const storage::Session& session,
                              const storage::SolverSettings& settings);

// Readiness (docs/conventions.md "When a solve is possible") of the included pairs with the
// session's thresholds.
Diagnostics Readiness(const storage::Session& session, const SolverInput& input);

// The state a session moves to when its solve fails with `code`: degenerate and inconsistent data
// say so, anything else is a failed solve.
storage::SessionState SessionStateOfError(ErrorCode code);

struct SolveOutcome {
  storage::SessionState state = storage::SessionState::kFailed;
  std::string reason;          // for degenerate / failed
  nlohmann::json calibration;  // the document when solved, else null
  double seconds = 0.0;
  // The session's pairs changed while it ran: a solved outcome is kept in the history as stale
  // (never the latest calibration), and the caller must have the session solved again.
  bool stale = false;
  // The refinement's estimate, the start of the session's next solve (none when it did not run).
  std::optional<WarmStart> next_start;
};
// `warm`: the start of the refinement beside the closed form (solver/refine.h WarmStart).
SolveOutcome SolveSession(const storage::Session& session, const SolverInput& input,
                          const storage::SolverSettings& settings,
                          const std::optional<WarmStart>& warm = std::nullopt);

// The settings a solve of `session` under `settings` depends on, as one string: a warm start is
// handed to a solve only under the key it was solved under.
std::string WarmStartKey(const storage::Session& session, const storage::SolverSettings& settings);

// The start the refinement of a solved calibration leaves for the next solve.
std::optional<WarmStart> NextStart(const Calibration& calibration);

// Runs a solve on the store's current data and records it: a solved outcome is stored as a solve
// (with the session's new state in the same transaction, and the revision its pairs were read at,
// so that the store marks it stale when they changed meanwhile), a degenerate or failed one as the
// session's state and reason. Returns the outcome, or the storage failure. Whatever happens after
// the session is marked `solving`, it does not stay so: a failure to read, solve or store leaves
// it `failed` with the reason in `state_reason` (when even that cannot be written, a restart's
// catch-up solves it again). With `warm_starts`, the refinement may start from the session's
// previous solve under the same settings, and a stored solve leaves its own start there.
storage::StoreResult<SolveOutcome> SolveAndRecord(
    storage::Store& store, const std::string& id, storage::SolveTrigger trigger,
    const std::optional<storage::SolverSettings>& settings, WarmStarts* warm_starts = nullptr);

}  // namespace handeye::server
