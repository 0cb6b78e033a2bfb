#include "api/dataset_json.h"

#include <cmath>
#include <exception>
#include <map>
#include <optional>
#include <utility>

#include "api/constraints_json.h"
#include "api/json_text.h"
#include "api/stream_json.h"
#include "solver/setting_names.h"

namespace handeye {
namespace {

using nlohmann::json;

// Reads the string field `key` of object `j` as one of `names`, re-homing the error at the field.
template <typename Enum, std::size_t N>
Result<Enum> ParseNameField(const json& j, const std::string& path, const char* key,
                            const NameTable<Enum, N>& names) {
  const std::string field = JsonPointerChild(path, key);
  if (!j[key].is_string()) return TypeError(field, "string " + names.Choices(), j[key]);
  Result<Enum> value = names.Parse(j[key].get<std::string>());
  if (!value) return Error::InvalidInput(field, value.error().message);
  return value;
}

// Exactly one of "pairs" or both streams; the stream settings only with the streams.
std::optional<Error> CheckPairsOrStreams(const json& doc) {
  const bool robot = doc.contains("robot_stream");
  const bool camera = doc.contains("camera_stream");
  const bool pairs = doc.contains("pairs");
  if (pairs && (robot || camera)) {
    return Error::InvalidInput(robot ? "/robot_stream" : "/camera_stream",
                               "a dataset has either \"pairs\" or \"robot_stream\" and "
                               "\"camera_stream\", not both");
  }
  if (pairs || (!robot && !camera)) {
    for (const char* key : {"time_offset_s", "stream"}) {
      if (!doc.contains(key)) continue;
      return Error::InvalidInput(JsonPointerChild("", key),
                                 "applies only to a stream dataset (\"robot_stream\" and "
                                 "\"camera_stream\" instead of \"pairs\")");
    }
  }
  if (pairs) return std::nullopt;
  if (!robot && !camera) {
    return Error::InvalidInput("/pairs",
                               "is required (or \"robot_stream\" and \"camera_stream\" for a "
                               "stream dataset)");
  }
  if (!robot) {
    return Error::InvalidInput("/robot_stream",
                               "is required with \"camera_stream\": a stream dataset has both");
  }
  if (!camera) {
    return Error::InvalidInput("/camera_stream",
                               "is required with \"robot_stream\": a stream dataset has both");
  }
  return std::nullopt;
}

// "robot_stream", "camera_stream" and the stream settings into *dataset.
std::optional<Error> ParseStreams(const json& doc, const PoseParseOptions& options,
                                  Dataset* dataset) {
  dataset->has_streams = true;
  for (const char* key : {"robot_stream", "camera_stream"}) {
    const std::string path = JsonPointerChild("", key);
    auto samples = ParseStreamSamples(doc[key], dataset->units, path, options, &dataset->repairs);
    if (!samples) return samples.error();
    if (samples->size() < kMinStreamSampleCount) {
      return Error::InvalidInput(path, "has " + std::to_string(samples->size()) +
                                           " samples: a stream needs at least " +
                                           std::to_string(kMinStreamSampleCount));
    }
    (std::string_view(key) == "robot_stream" ? dataset->robot_stream : dataset->camera_stream) =
        std::move(*samples);
  }
  return ParseStreamSettings(doc, &dataset->stream);
}

Result<Dataset> ParseDatasetUnchecked(const json& doc, const PoseParseOptions& options) {
  if (!doc.is_object()) return TypeError("", "dataset object", doc);
  for (const auto& [key, value] : doc.items()) {
    static const char* const kKnown[] = {
        "configuration", "units",         "pairing",       "pairs", "name",
        "description",   "reference_X",   "constraints",   "noise", "frames",
        "robot_stream",  "camera_stream", "time_offset_s", "stream"};
    bool known = false;
    for (const char* name : kKnown) known = known || key == name;
    if (!known) {
      return Error::InvalidInput(JsonPointerChild("", key), "unknown field '" + key + "'");
    }
  }

  Dataset dataset;
  if (!doc.contains("configuration")) {
    return Error::InvalidInput("/configuration",
                               "is required (" + kConfigurationNames.Choices() + ")");
  }
  auto configuration = ParseNameField(doc, "", "configuration", kConfigurationNames);
  if (!configuration) return configuration.error();
  dataset.configuration = *configuration;

  if (doc.contains("units")) {
    auto units = ParseUnits(doc["units"], "/units");
    if (!units) return units.error();
    dataset.units = *units;
  }
  if (doc.contains("pairing")) {
    auto pairing = ParseNameField(doc, "", "pairing", kPairingNames);
    if (!pairing) return pairing.error();
    dataset.pairing = *pairing;
  }

  if (doc.contains("constraints")) {
    auto constraint = ParseConstraints(doc["constraints"], "/constraints", dataset.units.length);
    if (!constraint) return constraint.error();
    dataset.constraint = *constraint;
  }
  if (doc.contains("noise")) {
    auto noise = ParseNoiseJson(doc["noise"], "/noise", dataset.units.length);
    if (!noise) return noise.error();
    dataset.noise = *noise;
  }
  if (doc.contains("frames")) {
    auto frames = ParseFrames(doc["frames"], "/frames");
    if (!frames) return frames.error();
    dataset.frames = *frames;
  }

  if (auto e = CheckPairsOrStreams(doc)) return *e;
  if (!doc.contains("pairs")) {
    if (auto e = ParseStreams(doc, options, &dataset)) return *e;
    return dataset;
  }
  const json& pairs = doc["pairs"];
  if (!pairs.is_array()) return TypeError("/pairs", "array of pose pairs", pairs);
  std::map<std::string, std::size_t> first_with_id;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const std::string path = JsonPointerChild("/pairs", i);
    std::string id;
    auto pair = ParsePairJson(pairs[i], dataset.units, path, static_cast<int>(i), &id, options,
                              &dataset.repairs);
    if (!pair) return pair.error();
    if (!id.empty()) {
      const auto [it, inserted] = first_with_id.emplace(id, i);
      if (!inserted) {
        return Error::InvalidInput(
            JsonPointerChild(path, "id"),
            "duplicate id '" + id + "' (also used by pair " + std::to_string(it->second) + ")");
      }
    }
    dataset.pairs.push_back(*pair);
    dataset.ids.push_back(id);
  }
  return dataset;
}

}  // namespace

Result<Configuration> ParseConfiguration(std::string_view name) {
  return kConfigurationNames.Parse(name);
}

std::string ConfigurationName(Configuration configuration) {
  return std::string(kConfigurationNames.Name(configuration));
}

Result<Pairing> ParsePairing(std::string_view name) { return kPairingNames.Parse(name); }

std::string PairingName(Pairing pairing) { return std::string(kPairingNames.Name(pairing)); }

Result<Units> ParseUnits(const nlohmann::json& j, const std::string& path) {
  if (!j.is_object()) return TypeError(path, "object {\"length\", \"angle\"}", j);
  Units units;
  for (const auto& [key, value] : j.items()) {
    if (key == "length") {
      auto unit = ParseNameField(j, path, "length", kLengthUnitNames);
      if (!unit) return unit.error();
      units.length = *unit;
    } else if (key == "angle") {
      auto unit = ParseNameField(j, path, "angle", kAngleUnitNames);
      if (!unit) return unit.error();
      units.angle = *unit;
    } else {
      return Error::InvalidInput(JsonPointerChild(path, key), "unknown field '" + key + "'");
    }
  }
  return units;
}

Result<PosePair> ParsePairJson(const nlohmann::json& pair, const Units& units,
                               const std::string& path, int index, std::string* id_out,
                               const PoseParseOptions& options, PoseRepairs* repairs) {
  if (id_out) id_out->clear();
  if (!pair.is_object()) return TypeError(path, "pair object {\"robot\", \"camera\"}", pair);
  for (const auto& [key, value] : pair.items()) {
    if (key != "robot" && key != "camera" && key != "id" && key != "timestamp") {
      return Error::InvalidInput(JsonPointerChild(path, key), "unknown field '" + key + "'");
    }
  }
  PosePair out;
  out.index = index;
  for (const char* side : {"robot", "camera"}) {
    const std::string side_path = JsonPointerChild(path, side);
    if (!pair.contains(side)) return Error::InvalidInput(side_path, "is required");
    auto pose = ParsePose(pair[side], units, side_path, options, repairs);
    if (!pose) return pose.error();
    (std::string_view(side) == "robot" ? out.T_base_flange : out.T_cam_target) = *pose;
  }
  if (pair.contains("id")) {
    const json& id = pair["id"];
    const std::string id_path = JsonPointerChild(path, "id");
    if (!id.is_string()) return TypeError(id_path, "string", id);
    if (id.get<std::string>().empty()) return Error::InvalidInput(id_path, "must not be empty");
    if (id_out) *id_out = id.get<std::string>();
  }
  if (pair.contains("timestamp")) {
    const json& ts = pair["timestamp"];
    const std::string ts_path = JsonPointerChild(path, "timestamp");
    if (ts.is_number()) {
      if (!std::isfinite(ts.get<double>())) {
        return Error::InvalidInput(ts_path, "must be a string or a finite number");
      }
    } else if (!ts.is_string()) {
      return TypeError(ts_path, "string or number", ts);
    }
  }
  return out;
}

Result<Dataset> ParseDataset(const nlohmann::json& doc, const PoseParseOptions& options) {
  try {
    return ParseDatasetUnchecked(doc, options);
  } catch (const std::exception& e) {  // should not happen: every access is type-checked
    return Error::InvalidInput("", std::string("invalid dataset: ") + e.what());
  }
}

Result<Dataset> ParseDatasetText(std::string_view text, const PoseParseOptions& options) {
  Result<json> doc = ParseJsonText(text);
  if (!doc) return doc.error();
  return ParseDataset(*doc, options);
}

}  // namespace handeye
