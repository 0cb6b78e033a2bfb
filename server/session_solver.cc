#include "server/session_solver.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "api/calibration_json.h"
#include "api/dataset_json.h"
#include "api/units.h"
#include "server/motion_residuals.h"
#include "server/session_json.h"
#include "server/solved_model.h"
#include "server/stored_repairs.h"
#include "server/stream_solver.h"

namespace handeye::server {

using nlohmann::json;
using storage::SessionState;

SolverInput ToSolverInput(const std::vector<storage::PairRecord>& records) {
  SolverInput input;
  input.ids.resize(records.size());
  for (const storage::PairRecord& r : records) {
    const auto index = static_cast<std::size_t>(r.index);
    if (index >= input.ids.size()) input.ids.resize(index + 1);
    input.ids[index] = r.client_id.value_or("");
    if (r.excluded) {
      ++input.excluded;
      continue;
    }
    input.pairs.push_back({r.T_base_flange, r.T_cam_target, static_cast<int>(r.index)});
  }
  return input;
}

CalibrationOptions OptionsFor(const storage::Session& session,
                              const storage::SolverSettings& settings) {
  CalibrationOptions options;
  options.configuration = session.spec.configuration;
  options.pairing = session.spec.pairing;
  options.method = settings.method;
  options.translation_norm = settings.translation_norm;
  options.thresholds.min_rotation_deg = session.spec.auto_solve.min_rotation_deg;
  options.thresholds.min_axis_angle_deg = session.spec.auto_solve.min_axis_angle_deg;
  options.refine = settings.refine;
  options.axis_constraint = ConstraintOf(settings, session.spec.length_unit);
  ApplyNoiseSpec(SolverNoise(settings, session.spec.length_unit), options.refinement);
  return options;
}

Diagnostics Readiness(const storage::Session& session, const SolverInput& input) {
  const CalibrationOptions options = OptionsFor(session, session.spec.solver);
  const std::vector<Motion> motions = CalibrationMotions(input.pairs, options);
  const std::vector<Motion> usable = UsableMotions(motions, options.thresholds);
  return DiagnosePairs(input.pairs, usable, static_cast<int>(motions.size()), options.configuration,
                       options.thresholds);
}

std::optional<WarmStart> NextStart(const Calibration& calibration) {
  if (!calibration.refinement) return std::nullopt;
  return WarmStart{calibration.estimate.X, calibration.Y, calibration.refinement->noise.free_model};
}

SessionState SessionStateOfError(ErrorCode code) {
  switch (code) {
    case ErrorCode::kDegenerate:
      return SessionState::kDegenerate;
    case ErrorCode::kInconsistent:
      return SessionState::kInconsistent;
    default:
      return SessionState::kFailed;
  }
}

SolveOutcome SolveSession(const storage::Session& session, const SolverInput& input,
                          const storage::SolverSettings& settings,
                          const std::optional<WarmStart>& warm) {
  const auto start = std::chrono::steady_clock::now();
  SolveOutcome outcome;
  CalibrationOptions options = OptionsFor(session, settings);
  options.refinement.warm_start = warm;
  const Result<Calibration> calibration = Calibrate(input.pairs, options);
  if (calibration) {
    outcome.state = SessionState::kSolved;
    outcome.next_start = NextStart(*calibration);
    outcome.calibration = CalibrationToJson(*calibration, session.spec.length_unit, input.ids);
    AddPoseRepairs(outcome.calibration, input.repairs);
    outcome.calibration["frames"] = FramesToJson(SessionFrames(session));
  } else {
    outcome.state = SessionStateOfError(calibration.error().code);
    outcome.reason = calibration.error().message;
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

namespace {

// A test hook (issue 11 item 4): HANDEYE_TEST_MANUAL_SOLVE_PAUSE_MS makes every manual solve wait
// this long after reading its pairs (and say so in the log), so that a test can change them
// meanwhile, deterministically. Unset (always, outside tests): no pause.
void TestPauseAfterRead(storage::SolveTrigger trigger, const storage::Session& session) {
  static const long pause_ms = [] {
    const char* value = std::getenv("HANDEYE_TEST_MANUAL_SOLVE_PAUSE_MS");
    return value != nullptr ? std::strtol(value, nullptr, 10) : 0L;
  }();
  if (trigger != storage::SolveTrigger::kManual || pause_ms <= 0) return;
  spdlog::warn("test hook: manual solve of session {} read revision {}; pausing {} ms", session.id,
               session.revision, pause_ms);
  std::this_thread::sleep_for(std::chrono::milliseconds(pause_ms));
}

// Leaves `solving` for `failed` with the reason; returns `status` (the failure to report).
storage::Status RecordFailure(storage::Store& store, const std::string& id,
                              const std::string& reason, storage::Status status) {
  auto recorded = store.UpdateSessionState(id, SessionState::kFailed, reason, std::nullopt);
  if (!recorded && !recorded.status().IsNotFound()) {
    // Still `solving` in the database; a restart's catch-up takes it up again.
    spdlog::error("session {}: cannot record the failed solve ({}): {}", id, reason,
                  recorded.status().ToString());
  }
  return status;
}

std::string OptionsJson(const storage::SolverSettings& chosen) {
  return json{
      {"method", MethodName(chosen.method)},
      {"translation_norm", NormName(chosen.translation_norm)},
      {"refine", chosen.refine},
      {"constraints", ConstraintsJsonOf(chosen)},
      {"noise", NoiseSpecToJson(SolverNoise(chosen, LengthUnit::kMetre), LengthUnit::kMetre)}}
      .dump();
}

// The session's previous solve under the same settings, if `warm_starts` keeps one.
std::optional<WarmStart> WarmStartFor(WarmStarts* warm_starts, const storage::Session& session,
                                      const storage::SolverSettings& chosen) {
  if (warm_starts == nullptr) return std::nullopt;
  return warm_starts->Get(session.id, WarmStartKey(session, chosen));
}

}  // namespace

std::string WarmStartKey(const storage::Session& session, const storage::SolverSettings& settings) {
  const storage::SessionSpec& spec = session.spec;
  return json{
      {"options", OptionsJson(settings)},
      {"configuration", ConfigurationName(spec.configuration)},
      {"pairing", PairingName(spec.pairing)},
      {"intake", storage::IntakeName(spec.intake)},
      {"thresholds_deg",
       json::array({spec.auto_solve.min_rotation_deg, spec.auto_solve.min_axis_angle_deg})},
      {"units", json::array({LengthUnitName(spec.length_unit), AngleUnitName(spec.angle_unit)})}}
      .dump();
}

storage::StoreResult<SolveOutcome> SolveAndRecord(
    storage::Store& store, const std::string& id, storage::SolveTrigger trigger,
    const std::optional<storage::SolverSettings>& settings, WarmStarts* warm_starts) {
  auto marked = store.UpdateSessionState(id, SessionState::kSolving, "", std::nullopt);
  if (!marked) return marked.status();
  // From here on, every path takes the session out of `solving`.
  storage::Session session;
  SolveOutcome outcome;
  const auto solve_guarded = [&](const auto& solve) {
    try {
      outcome = solve();
    } catch (const std::exception& e) {  // std::bad_alloc on a huge session, a JSON error
      outcome.state = SessionState::kFailed;
      outcome.reason = std::string("the solve stopped: ") + e.what();
    }
  };
  storage::SolverSettings chosen;
  if (marked->spec.intake == storage::Intake::kStream) {
    auto read = store.GetSessionStreams(id);  // both streams and their revision, one snapshot
    if (!read) {
      return RecordFailure(store, id, "the streams could not be read: " + read.status().ToString(),
                           read.status());
    }
    session = read->session;
    TestPauseAfterRead(trigger, session);
    chosen = settings.value_or(session.spec.solver);
    const std::optional<WarmStart> warm = WarmStartFor(warm_starts, session, chosen);
    solve_guarded([&] { return SolveStreamSession(*read, chosen, warm); });
  } else {
    auto read = store.GetSessionPairs(id);  // the pairs and the revision they are at, one snapshot
    if (!read) {
      return RecordFailure(store, id, "the pairs could not be read: " + read.status().ToString(),
                           read.status());
    }
    session = read->session;
    TestPauseAfterRead(trigger, session);
    chosen = settings.value_or(session.spec.solver);
    SolverInput input = ToSolverInput(read->pairs);
    input.repairs = StoredPoseRepairs(read->pairs, SessionUnits(session));
    const std::optional<WarmStart> warm = WarmStartFor(warm_starts, session, chosen);
    solve_guarded([&] { return SolveSession(session, input, chosen, warm); });
  }
  if (outcome.state == SessionState::kSolved) {
    storage::NewSolve solve;
    solve.trigger = trigger;
    solve.method = chosen.method;
    solve.options_json = OptionsJson(chosen);
    // Without the per-motion rows (pose sessions): they are formed again on request.
    solve.calibration_json = StoredCalibrationText(outcome.calibration, session.spec.intake);
    solve.new_state = SessionState::kSolved;
    solve.read_revision = session.revision;
    auto stored = store.AddSolve(id, solve);
    if (!stored) {
      return RecordFailure(store, id,
                           "the solve could not be stored: " + stored.status().ToString(),
                           stored.status());
    }
    // Stale or not, its estimate is a fair start for the next solve of the same cell.
    if (warm_starts != nullptr && outcome.next_start) {
      warm_starts->Put(id, WarmStartKey(session, chosen), *outcome.next_start);
    }
    outcome.calibration["solve_number"] = stored->number;
    outcome.stale = stored->stale;
    if (outcome.stale) outcome.calibration["stale"] = true;
    return outcome;
  }
  // Degenerate or failed: the session's state says why, unless the session changed meanwhile
  // (then the verdict may be stale: the session is evaluated again).
  auto updated = store.UpdateSessionState(id, outcome.state, outcome.reason, session.revision);
  if (updated.status().IsConflict()) {
    outcome.stale = true;
    updated = store.UpdateSessionState(id, SessionState::kReady,
                                       "the session changed while it was solved", std::nullopt);
  }
  if (!updated) {
    return RecordFailure(store, id,
                         "the solve's outcome could not be stored: " + updated.status().ToString(),
                         updated.status());
  }
  return outcome;
}

}  // namespace handeye::server
