#include "api/stream_json.h"

#include <cmath>
#include <cstdint>
#include <sstream>

namespace handeye {

using nlohmann::json;

Result<TimedPose> ParseStreamSample(const json& sample, const Units& units, const std::string& path,
                                    const PoseParseOptions& options, PoseRepairs* repairs) {
  if (!sample.is_object()) return TypeError(path, "sample object {\"t\", \"pose\"}", sample);
  for (const auto& [key, value] : sample.items()) {
    if (key != "t" && key != "pose") {
      return Error::InvalidInput(JsonPointerChild(path, key),
                                 "unknown field '" + key + "' (a sample has \"t\" and \"pose\")");
    }
  }
  if (!sample.contains("t")) {
    return Error::InvalidInput(JsonPointerChild(path, "t"),
                               "is required: the sample's time in seconds on the sender's clock");
  }
  const json& t = sample["t"];
  if (!t.is_number()) return TypeError(JsonPointerChild(path, "t"), "number (seconds)", t);
  const double t_s = t.get<double>();
  if (!std::isfinite(t_s)) {
    return Error::InvalidInput(JsonPointerChild(path, "t"), "must be finite");
  }
  if (!sample.contains("pose")) {
    return Error::InvalidInput(JsonPointerChild(path, "pose"), "is required");
  }
  Result<Pose> pose =
      ParsePose(sample["pose"], units, JsonPointerChild(path, "pose"), options, repairs);
  if (!pose) return pose.error();
  return TimedPose{t_s, *pose};
}

Result<std::vector<TimedPose>> ParseStreamSamples(const json& samples, const Units& units,
                                                  const std::string& path,
                                                  const PoseParseOptions& options,
                                                  PoseRepairs* repairs) {
  if (!samples.is_array()) return TypeError(path, "array of samples {\"t\", \"pose\"}", samples);
  std::vector<TimedPose> out;
  out.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    Result<TimedPose> sample =
        ParseStreamSample(samples[i], units, JsonPointerChild(path, i), options, repairs);
    if (!sample) return sample.error();
    out.push_back(*sample);
  }
  return out;
}

namespace {

std::string Text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// `object[key]` (when present) into *out, a number of seconds within [min, max].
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

}  // namespace

std::optional<Error> ParseStreamSettings(const json& doc, StreamOptions* options) {
  if (doc.contains("time_offset_s")) {
    double offset = 0.0;
    if (auto e = ReadSeconds(doc, "", "time_offset_s", -kMaxStreamOffsetSeconds,
                             kMaxStreamOffsetSeconds, &offset)) {
      return e;
    }
    options->fixed_offset_s = offset;
  }
  if (!doc.contains("stream")) return std::nullopt;
  const json& limits = doc["stream"];
  if (!limits.is_object()) return TypeError("/stream", "object", limits);
  for (const auto& [key, value] : limits.items()) {
    if (key != "max_offset_s" && key != "max_robot_gap_s" && key != "max_samples") {
      return Error::InvalidInput(
          JsonPointerChild("/stream", key),
          "unknown field '" + key + "' (max_offset_s, max_robot_gap_s, max_samples)");
    }
  }
  if (auto e = ReadSeconds(limits, "/stream", "max_offset_s", 0.001, kMaxStreamOffsetSeconds,
                           &options->max_offset_s)) {
    return e;
  }
  if (auto e = ReadSeconds(limits, "/stream", "max_robot_gap_s", 0.0001, 1.0,
                           &options->max_robot_gap_s)) {
    return e;
  }
  if (limits.contains("max_samples")) {
    const json& value = limits["max_samples"];
    if (!value.is_number_integer() || value.get<std::int64_t>() < 10 ||
        value.get<std::int64_t>() > 5000) {
      return Error::InvalidInput("/stream/max_samples", "must be an integer from 10 to 5000");
    }
    options->max_samples = value.get<int>();
  }
  return std::nullopt;
}

void AddStreamResult(json& document, const StreamCalibration& calibration) {
  document["time_offset"] = {{"seconds", calibration.time_offset.seconds},
                             {"sd", calibration.time_offset.sd},
                             {"estimated", calibration.time_offset.estimated}};
  document["stream"] = {{"robot_samples", calibration.counts.robot_samples},
                        {"camera_samples", calibration.counts.camera_samples},
                        {"used", calibration.counts.used}};
}

std::vector<std::string> StreamSampleIds(const StreamCalibration& calibration,
                                         std::size_t camera_samples) {
  std::vector<std::string> ids(camera_samples);
  for (std::size_t k = 0; k < calibration.pairs.size(); ++k) {
    const auto index = static_cast<std::size_t>(calibration.pairs[k].index);
    if (index >= ids.size() || k >= calibration.used_camera_times_s.size()) continue;
    std::ostringstream text;
    text.precision(15);
    text << "t=" << calibration.used_camera_times_s[k];
    ids[index] = text.str();
  }
  return ids;
}

json StreamSampleToJson(const TimedPose& sample, LengthUnit unit) {
  return {{"t", sample.t_s}, {"pose", PoseToJson(sample.pose, unit)}};
}

}  // namespace handeye
