#include "server/session_solver.h"

#include <chrono>

#include "api/calibration_json.h"
#include "api/units.h"
#include "server/session_json.h"

namespace handeye::server {

using nlohmann::json;
using storage::SessionState;

// About 320 stops of all pairs: beyond, sessions solve on consecutive pairs (memory and time).
constexpr std::size_t kMaxAllPairsMotions = 50000;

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
  options.method = ParseMethod(settings.method).ok() ? *ParseMethod(settings.method) : Method::kIdq;
  options.translation_norm = ParseTranslationNorm(settings.translation_norm).ok()
                                 ? *ParseTranslationNorm(settings.translation_norm)
                                 : TranslationNorm::kLinf;
  options.thresholds.min_rotation_deg = session.spec.auto_solve.min_rotation_deg;
  options.thresholds.min_axis_angle_deg = session.spec.auto_solve.min_axis_angle_deg;
  options.max_all_pairs_motions = kMaxAllPairsMotions;
  options.refine = settings.refine;
  options.axis_constraint = ConstraintOf(settings, session.spec.length_unit);
  const Result<LengthUnit> unit = ParseLengthUnit(session.spec.length_unit);
  ApplyNoiseSpec(SolverNoise(settings, unit ? *unit : LengthUnit::kMetre), options.refinement);
  return options;
}

Diagnostics Readiness(const storage::Session& session, const SolverInput& input) {
  const CalibrationOptions options = OptionsFor(session, session.spec.solver);
  const std::vector<Motion> motions = FormMotions(input.pairs, options.configuration,
                                                  EffectivePairing(input.pairs.size(), options));
  const std::vector<Motion> usable = UsableMotions(motions, options.thresholds);
  return DiagnosePairs(input.pairs, usable, static_cast<int>(motions.size()), options.configuration,
                       options.thresholds);
}

SolveOutcome SolveSession(const storage::Session& session, const SolverInput& input,
                          const storage::SolverSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  SolveOutcome outcome;
  const Result<Calibration> calibration = Calibrate(input.pairs, OptionsFor(session, settings));
  if (calibration) {
    const Result<LengthUnit> unit = ParseLengthUnit(session.spec.length_unit);
    outcome.state = SessionState::kSolved;
    outcome.calibration =
        CalibrationToJson(*calibration, unit ? *unit : LengthUnit::kMetre, input.ids);
  } else {
    const bool degenerate = calibration.error().code == ErrorCode::kDegenerate;
    outcome.state = degenerate ? SessionState::kDegenerate : SessionState::kFailed;
    outcome.reason = calibration.error().message;
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

storage::StoreResult<SolveOutcome> SolveAndRecord(
    storage::Store& store, const std::string& id, storage::SolveTrigger trigger,
    const std::optional<storage::SolverSettings>& settings) {
  auto session = store.GetSession(id);
  if (!session) return session.status();
  auto marked = store.UpdateSessionState(id, SessionState::kSolving, "", std::nullopt);
  if (!marked) return marked.status();
  auto pairs = store.GetPairs(id);
  if (!pairs) return pairs.status();

  const storage::SolverSettings chosen = settings.value_or(session->spec.solver);
  SolveOutcome outcome = SolveSession(*session, ToSolverInput(*pairs), chosen);
  if (outcome.state == SessionState::kSolved) {
    storage::NewSolve solve;
    solve.trigger = trigger;
    solve.method = chosen.method;
    solve.options_json =
        json{
            {"method", chosen.method},
            {"translation_norm", chosen.translation_norm},
            {"refine", chosen.refine},
            {"constraints", ConstraintsJsonOf(chosen)},
            {"noise", NoiseSpecToJson(SolverNoise(chosen, LengthUnit::kMetre), LengthUnit::kMetre)}}
            .dump();
    solve.calibration_json =
        outcome.calibration.dump(-1, ' ', false, json::error_handler_t::replace);
    solve.new_state = SessionState::kSolved;
    auto stored = store.AddSolve(id, solve);
    if (!stored) return stored.status();
    outcome.calibration["solve_number"] = stored->number;
  } else {
    // Degenerate data wait for more stops: the session keeps collecting, with the reason.
    const SessionState state =
        outcome.state == SessionState::kDegenerate ? SessionState::kDegenerate : outcome.state;
    auto updated = store.UpdateSessionState(id, state, outcome.reason, std::nullopt);
    if (!updated) return updated.status();
  }
  return outcome;
}

}  // namespace handeye::server
