#include "server/stream_settings.h"

#include "api/pose_json.h"
#include "api/stream_json.h"

namespace handeye::server {

using nlohmann::json;

namespace {

// The settings ride in the solver options as {"stream_settings": {"time_offset_s"?, "stream"?}},
// exactly as the session's body gave them, and are read back with the same parser.
constexpr const char* kOptionsKey = "stream_settings";

json StoredSettings(const storage::Session& session) {
  const json options = json::parse(session.spec.solver.options_json, nullptr, false);
  if (!options.is_object() || !options.contains(kOptionsKey)) return json::object();
  return options[kOptionsKey];
}

}  // namespace

std::optional<Error> ReadStreamSettings(const json& body, storage::SessionSpec* spec) {
  const bool stream = spec->intake == storage::Intake::kStream;
  json given = json::object();
  for (const char* key : {"time_offset_s", "stream"}) {
    if (!body.contains(key)) continue;
    if (!stream) {
      return Error::InvalidInput(JsonPointerChild("", key),
                                 "applies only to a stream session (\"pairing\": \"stream\")");
    }
    given[key] = body[key];
  }
  if (!stream) return std::nullopt;
  StreamOptions options;
  if (auto e = ParseStreamSettings(given, &options)) return e;
  json solver_options = json::parse(spec->solver.options_json, nullptr, false);
  if (!solver_options.is_object()) solver_options = json::object();
  solver_options[kOptionsKey] = given;
  spec->solver.options_json = solver_options.dump();
  return std::nullopt;
}

StreamOptions StreamOptionsOf(const storage::Session& session) {
  StreamOptions options;
  // Validated when the session was created: an error here leaves the defaults.
  (void)ParseStreamSettings(StoredSettings(session), &options);
  return options;
}

json StreamSettingsJson(const storage::Session& session) {
  const StreamOptions options = StreamOptionsOf(session);
  return {{"robot_samples", session.robot_sample_count},
          {"camera_samples", session.camera_sample_count},
          {"time_offset_s", options.fixed_offset_s ? json(*options.fixed_offset_s) : json(nullptr)},
          {"max_offset_s", options.max_offset_s},
          {"max_robot_gap_s", options.max_robot_gap_s},
          {"max_samples", options.max_samples}};
}

}  // namespace handeye::server
