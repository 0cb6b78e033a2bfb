#include "api/stream_json.h"

#include <cmath>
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
