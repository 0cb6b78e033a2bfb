#include "server/session_json.h"

#include <algorithm>
#include <cmath>

#include "api/calibration_json.h"
#include "api/constraints_json.h"
#include "api/dataset_json.h"
#include "api/pose_json.h"
#include "server/guidance_settings.h"
#include "server/http_util.h"
#include "server/stream_settings.h"
#include "solver/setting_names.h"

namespace handeye::server {

namespace {

using nlohmann::json;

Error Invalid(const std::string& path, const std::string& message) {
  return Error::InvalidInput(path, message);
}

// Rejects keys outside `allowed` at `path`.
std::optional<Error> UnknownKey(const json& object, const std::string& path,
                                std::initializer_list<const char*> allowed) {
  return RejectUnknownKeys(object, path, allowed);
}

std::optional<Error> ReadString(const json& object, const std::string& path, const char* key,
                                std::string* out) {
  if (!object.contains(key)) return std::nullopt;
  if (!object[key].is_string())
    return TypeError(JsonPointerChild(path, key), "string", object[key]);
  *out = object[key].get<std::string>();
  return std::nullopt;
}

// The string field `key`, when present, as one of `names` into *out.
template <typename Enum, std::size_t N>
std::optional<Error> ReadName(const json& object, const std::string& path, const char* key,
                              const NameTable<Enum, N>& names, Enum* out) {
  if (!object.contains(key)) return std::nullopt;
  std::string name;
  if (auto e = ReadString(object, path, key, &name)) return e;
  const Result<Enum> value = names.Parse(name);
  if (!value) return Invalid(JsonPointerChild(path, key), value.error().message);
  *out = *value;
  return std::nullopt;
}

std::optional<Error> ReadBool(const json& object, const std::string& path, const char* key,
                              bool* out) {
  if (!object.contains(key)) return std::nullopt;
  if (!object[key].is_boolean())
    return TypeError(JsonPointerChild(path, key), "boolean", object[key]);
  *out = object[key].get<bool>();
  return std::nullopt;
}

std::optional<Error> ReadAngle(const json& object, const std::string& path, const char* key,
                               double* out) {
  if (!object.contains(key)) return std::nullopt;
  const json& v = object[key];
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0 ||
      v.get<double>() > 180) {
    return Invalid(JsonPointerChild(path, key), "must be a number of degrees from 0 to 180");
  }
  *out = v.get<double>();
  return std::nullopt;
}

std::optional<Error> ReadSolverSettings(const json& solver, const std::string& path,
                                        storage::SolverSettings* out) {
  if (!solver.is_object()) return TypeError(path, "object", solver);
  if (auto e = UnknownKey(solver, path, {"method", "translation_norm", "refine", "noise"}))
    return e;
  if (solver.contains("noise")) {
    // Validated here, kept as given (the session's unit) and read at solve time.
    const Result<NoiseSpec> noise =
        ParseNoiseJson(solver["noise"], path + "/noise", LengthUnit::kMetre);
    if (!noise) return noise.error();
    json options = json::parse(out->options_json, nullptr, false);
    if (!options.is_object()) options = json::object();
    options["noise"] = NoiseSpecToJson(*noise, LengthUnit::kMetre);
    out->options_json = options.dump();
  }
  if (auto e = ReadName(solver, path, "method", kMethodNames, &out->method)) return e;
  if (auto e = ReadName(solver, path, "translation_norm", kTranslationNormNames,
                        &out->translation_norm)) {
    return e;
  }
  return ReadBool(solver, path, "refine", &out->refine);
}

// `object`'s "constraints", validated, into settings->options_json.
std::optional<Error> ReadConstraints(const json& object, const std::string& path,
                                     LengthUnit length_unit, storage::SolverSettings* settings) {
  if (!object.is_object() || !object.contains("constraints")) return std::nullopt;
  const Result<AxisConstraint> constraint =
      ParseConstraints(object["constraints"], JsonPointerChild(path, "constraints"), length_unit);
  if (!constraint) return constraint.error();
  json options = json::parse(settings->options_json, nullptr, false);
  if (!options.is_object()) options = json::object();
  options["constraints"] = object["constraints"];
  settings->options_json = options.dump();
  return std::nullopt;
}

}  // namespace

json ConstraintsJsonOf(const storage::SolverSettings& settings) {
  const json options = json::parse(settings.options_json, nullptr, false);
  if (options.is_object() && options.contains("constraints") &&
      options["constraints"].is_object()) {
    return options["constraints"];
  }
  return json::object();
}

AxisConstraint ConstraintOf(const storage::SolverSettings& settings, LengthUnit length_unit) {
  const Result<AxisConstraint> constraint =
      ParseConstraints(ConstraintsJsonOf(settings), "/constraints", length_unit);
  return constraint ? *constraint : AxisConstraint{};
}

NoiseSpec SolverNoise(const storage::SolverSettings& settings, LengthUnit unit) {
  const json options = json::parse(settings.options_json, nullptr, false);
  if (!options.is_object() || !options.contains("noise")) return {};
  const Result<NoiseSpec> noise = ParseNoiseJson(options["noise"], "/noise", unit);
  return noise ? *noise : NoiseSpec{};
}

Result<storage::SessionSpec> ParseSessionSpec(const json& body) {
  if (!body.is_object()) return TypeError("", "object", body);
  if (auto e = UnknownKey(body, "",
                          {"name", "configuration", "units", "pairing", "solver", "auto_solve",
                           "target", "view", "workspace", "robot_format", "verification_alpha",
                           "constraints", "frames", "time_offset_s", "stream"})) {
    return *e;
  }
  storage::SessionSpec spec;
  if (auto e = ReadString(body, "", "name", &spec.name)) return *e;
  // Characters are Unicode code points: every UTF-8 byte that is not a continuation byte.
  const auto characters = std::count_if(spec.name.begin(), spec.name.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  });
  if (characters > 200) return Invalid("/name", "must be at most 200 characters");
  if (!body.contains("configuration")) return Invalid("/configuration", "is required");
  if (auto e = ReadName(body, "", "configuration", kConfigurationNames, &spec.configuration))
    return *e;
  if (body.contains("units")) {
    Result<Units> units = ParseUnits(body["units"], "/units");
    if (!units) return units.error();
    spec.length_unit = units->length;
    spec.angle_unit = units->angle;
  }
  if (body.contains("pairing")) {
    std::string pairing;
    if (auto e = ReadString(body, "", "pairing", &pairing)) return *e;
    if (pairing == "stream") {
      spec.intake = storage::Intake::kStream;  // the samples it uses form all pairs
    } else {
      Result<Pairing> p = ParsePairing(pairing);
      if (!p) {
        return Invalid("/pairing", "unknown pairing '" + pairing +
                                       "': expected \"all\", \"consecutive\" or \"stream\"");
      }
      spec.pairing = *p;
    }
  }
  if (auto e = ReadStreamSettings(body, &spec)) return *e;
  if (body.contains("solver")) {
    if (auto e = ReadSolverSettings(body["solver"], "/solver", &spec.solver)) return *e;
  }
  if (body.contains("frames")) {
    Result<Frames> frames = ParseFrames(body["frames"], "/frames");
    if (!frames) return frames.error();
    // The frames ride in the free-form solver options, beside the other settings kept there.
    json options = json::parse(spec.solver.options_json, nullptr, false);
    if (!options.is_object()) options = json::object();
    options["frames"] = FramesToJson(*frames);
    spec.solver.options_json = options.dump();
  }
  if (body.contains("auto_solve")) {
    const json& a = body["auto_solve"];
    if (!a.is_object()) return TypeError("/auto_solve", "object", a);
    if (auto e =
            UnknownKey(a, "/auto_solve", {"enabled", "min_rotation_deg", "min_axis_angle_deg"}))
      return *e;
    if (auto e = ReadBool(a, "/auto_solve", "enabled", &spec.auto_solve.enabled)) return *e;
    if (auto e = ReadAngle(a, "/auto_solve", "min_rotation_deg", &spec.auto_solve.min_rotation_deg))
      return *e;
    if (auto e =
            ReadAngle(a, "/auto_solve", "min_axis_angle_deg", &spec.auto_solve.min_axis_angle_deg))
      return *e;
  }
  // Guidance settings (issue 15) ride in the free-form solver options.
  const LengthUnit unit = spec.length_unit;
  Result<GuidanceSettings> guidance = ParseGuidance(body, unit);
  if (!guidance) return guidance.error();
  spec.solver.options_json = OptionsWithGuidance(spec.solver.options_json, *guidance, unit);
  if (auto e = ReadConstraints(body, "", spec.length_unit, &spec.solver)) return *e;
  return spec;
}

Result<storage::SolverSettings> ParseSolveRequest(const json& body,
                                                  const storage::SolverSettings& defaults,
                                                  LengthUnit length_unit) {
  storage::SolverSettings settings = defaults;
  if (body.is_null()) return settings;
  json solver = body;
  if (solver.is_object()) solver.erase("constraints");
  if (auto e = ReadSolverSettings(solver, "", &settings)) return *e;
  if (auto e = ReadConstraints(body, "", length_unit, &settings)) return *e;
  return settings;
}

json SessionToJson(const storage::Session& s, const SessionStatus& status) {
  const Diagnostics& d = status.diagnostics;
  json warnings = d.warnings;
  if (status.repairs.count > 0) warnings.push_back(PoseRepairWarning(status.repairs));
  json doc = {{"id", s.id},
              {"name", s.spec.name},
              {"configuration", ConfigurationName(s.spec.configuration)},
              {"units",
               {{"length", LengthUnitName(s.spec.length_unit)},
                {"angle", AngleUnitName(s.spec.angle_unit)}}},
              {"pairing", s.spec.intake == storage::Intake::kStream ? std::string("stream")
                                                                    : PairingName(s.spec.pairing)},
              {"solver",
               {{"method", MethodName(s.spec.solver.method)},
                {"translation_norm", NormName(s.spec.solver.translation_norm)},
                {"refine", s.spec.solver.refine},
                {"noise", NoiseSpecToJson(SolverNoise(s.spec.solver, LengthUnit::kMetre),
                                          LengthUnit::kMetre)}}},
              {"auto_solve",
               {{"enabled", s.spec.auto_solve.enabled},
                {"min_rotation_deg", s.spec.auto_solve.min_rotation_deg},
                {"min_axis_angle_deg", s.spec.auto_solve.min_axis_angle_deg}}},
              {"constraints", ConstraintsJsonOf(s.spec.solver)},
              {"frames", FramesToJson(SessionFrames(s))},
              {"pose_count", status.pose_count},
              {"excluded_count", status.excluded_count},
              {"motion_count", d.motion_count},
              {"usable_motion_count", d.usable_motion_count},
              {"state", storage::SessionStateName(s.state)},
              {"state_reason", s.state_reason},
              {"readiness", {{"ready", d.ready}, {"reason", d.reason}}},
              {"diagnostics",
               {{"conditioning", d.conditioning},
                {"max_axis_angle_deg", d.max_axis_angle_deg},
                {"translation_rank_sv", d.translation_rank_sv},
                {"repaired_poses", PoseRepairsJson(status.repairs)},
                {"warnings", warnings}}},
              {"latest_solve", status.latest_solve},
              {"solve_count", s.solve_count},
              {"revision", s.revision},
              {"created_at", FormatTime(s.created_at_ms)},
              {"updated_at", FormatTime(s.updated_at_ms)}};
  const LengthUnit unit = s.spec.length_unit;
  doc.update(GuidanceJson(GuidanceFromOptions(s.spec.solver.options_json, unit), unit));
  doc["converged"] = status.converged;
  if (status.converged && s.state == storage::SessionState::kSolved) {
    doc["state_reason"] = "target reached after " + std::to_string(status.solve_stops) + " stops";
  } else if (status.more_stops && s.state == storage::SessionState::kSolved) {
    doc["readiness"]["reason"] =
        "about " + std::to_string(*status.more_stops) + " more stops to reach the target";
  }
  if (s.spec.intake == storage::Intake::kStream) doc["stream"] = StreamSettingsJson(s);
  doc["drift"] = {
      {"state", DriftStateName(status.drift.state)},
      {"since", status.drift.since_ms ? json(FormatTime(*status.drift.since_ms)) : json(nullptr)}};
  return doc;
}

Frames SessionFrames(const storage::Session& session) {
  return FramesOfDocument(json::parse(session.spec.solver.options_json, nullptr, false));
}

json PairToJson(const storage::PairRecord& pair) {
  json received = json::parse(pair.received_json, nullptr, false);
  auto matrix = [](const Pose& T) {
    json rows = json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
    return json{{"matrix", rows}};
  };
  return {{"index", pair.index},
          {"id", pair.client_id ? json(*pair.client_id) : json(nullptr)},
          {"robot", received.is_object() ? received.value("robot", json()) : json()},
          {"camera", received.is_object() ? received.value("camera", json()) : json()},
          {"excluded", pair.excluded},
          {"received_at", FormatTime(pair.received_at_ms)},
          {"canonical",
           {{"robot", matrix(pair.T_base_flange)}, {"camera", matrix(pair.T_cam_target)}}}};
}

json SolveSummaryJson(const storage::SolveRecord& solve) {
  json summary = {{"number", solve.number},
                  {"trigger", storage::SolveTriggerName(solve.trigger)},
                  {"method", MethodName(solve.method)},
                  {"created_at", FormatTime(solve.created_at_ms)},
                  {"read_revision", solve.read_revision},
                  {"stale", solve.stale}};
  const json doc = json::parse(solve.calibration_json, nullptr, false);
  if (doc.is_object()) {
    for (const char* key : kSolveSummaryFields) {
      if (doc.contains(key)) summary[key] = doc[key];
    }
    if (doc.contains("residuals")) {
      const json& r = doc["residuals"];
      for (const char* key : kSolveSummaryResidualFields) {
        if (r.contains(key)) summary["residuals"][key] = r[key];
      }
    }
  }
  return summary;
}

}  // namespace handeye::server
