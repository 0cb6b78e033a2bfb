#include "server/stream_settings.h"

#include <cmath>
#include <sstream>

#include "api/pose_json.h"

namespace handeye::server {

using nlohmann::json;

namespace {

// The longest clock offset a session may fix or search (seconds): beyond, the streams are not
// of one run.
constexpr double kMaxOffsetSeconds = 10.0;

std::string Text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

std::optional<Error> ReadSeconds(const json& object, const std::string& path, const char* key,
                                 double min, double max, double* out) {
  if (!object.contains(key)) return std::nullopt;
  const std::string field = JsonPointerChild(path, key);
  const json& value = object[key];
  if (!value.is_number()) return TypeError(field, "number (seconds)", value);
  const double seconds = value.get<double>();
  if (!std::isfinite(seconds) || seconds < min || seconds > max) {
    return Error::InvalidInput(
        field, "must be a number of seconds from " + Text(min) + " to " + Text(max));
  }
  *out = seconds;
  return std::nullopt;
}

json StoredStream(const storage::Session& session) {
  const json options = json::parse(session.spec.solver.options_json, nullptr, false);
  if (!options.is_object() || !options.contains("stream") || !options["stream"].is_object()) {
    return json::object();
  }
  return options["stream"];
}

}  // namespace

std::optional<Error> ReadStreamSettings(const json& body, storage::SessionSpec* spec) {
  const bool stream = spec->intake == storage::Intake::kStream;
  for (const char* key : {"time_offset_s", "stream"}) {
    if (body.contains(key) && !stream) {
      return Error::InvalidInput(JsonPointerChild("", key),
                                 "applies only to a stream session (\"pairing\": \"stream\")");
    }
  }
  if (!stream) return std::nullopt;
  json settings = json::object();
  double offset = 0.0;
  if (auto e =
          ReadSeconds(body, "", "time_offset_s", -kMaxOffsetSeconds, kMaxOffsetSeconds, &offset)) {
    return e;
  }
  if (body.contains("time_offset_s")) settings["time_offset_s"] = offset;
  if (body.contains("stream")) {
    const json& limits = body["stream"];
    if (!limits.is_object()) return TypeError("/stream", "object", limits);
    for (const auto& [key, value] : limits.items()) {
      if (key != "max_offset_s" && key != "max_robot_gap_s" && key != "max_samples") {
        return Error::InvalidInput(
            JsonPointerChild("/stream", key),
            "unknown field '" + key + "' (max_offset_s, max_robot_gap_s, max_samples)");
      }
    }
    double seconds = 0.0;
    if (auto e =
            ReadSeconds(limits, "/stream", "max_offset_s", 0.001, kMaxOffsetSeconds, &seconds)) {
      return e;
    }
    if (limits.contains("max_offset_s")) settings["max_offset_s"] = seconds;
    if (auto e = ReadSeconds(limits, "/stream", "max_robot_gap_s", 0.0001, 1.0, &seconds)) {
      return e;
    }
    if (limits.contains("max_robot_gap_s")) settings["max_robot_gap_s"] = seconds;
    if (limits.contains("max_samples")) {
      const json& value = limits["max_samples"];
      if (!value.is_number_integer() || value.get<std::int64_t>() < 10 ||
          value.get<std::int64_t>() > 5000) {
        return Error::InvalidInput("/stream/max_samples", "must be an integer from 10 to 5000");
      }
      settings["max_samples"] = value.get<int>();
    }
  }
  json options = json::parse(spec->solver.options_json, nullptr, false);
  if (!options.is_object()) options = json::object();
  options["stream"] = settings;
  spec->solver.options_json = options.dump();
  return std::nullopt;
}

StreamOptions StreamOptionsOf(const storage::Session& session) {
  StreamOptions options;
  const json stored = StoredStream(session);
  if (stored.contains("time_offset_s"))
    options.fixed_offset_s = stored["time_offset_s"].get<double>();
  options.max_offset_s = stored.value("max_offset_s", options.max_offset_s);
  options.max_robot_gap_s = stored.value("max_robot_gap_s", options.max_robot_gap_s);
  options.max_samples = stored.value("max_samples", options.max_samples);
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
