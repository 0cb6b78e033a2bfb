#include "tools/simulate_stream_command.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <ostream>
#include <sstream>

#include "api/dataset_json.h"
#include "solver/geometry.h"
#include "solver/status.h"
#include "solver/stream_simulation.h"
#include "tools/solve_command.h"

namespace handeye {

namespace {

using nlohmann::json;

// Translation and quaternion: a tenth of a matrix's size, and exact enough (17 digits).
json CompactPose(const Pose& T) {
  const QuatWxyz q = QuatFromRotation(T.linear());
  const Eigen::Vector3d t = T.translation();
  return {{"translation", {t.x(), t.y(), t.z()}}, {"quaternion_wxyz", {q(0), q(1), q(2), q(3)}}};
}

json Samples(const std::vector<TimedPose>& stream) {
  json samples = json::array();
  for (const TimedPose& sample : stream) {
    samples.push_back({{"t", sample.t_s}, {"pose", CompactPose(sample.pose)}});
  }
  return samples;
}

json MatrixPose(const Pose& T) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  return {{"matrix", rows}};
}

// The option out of range (its flag as the path), if any: the CLI's checks say the same; this
// guards in-process use.
std::optional<Error> OptionError(const SimulateStreamOptions& o) {
  if (!(o.duration_s >= 1.0 && o.duration_s <= 3600.0)) {
    return Error::InvalidInput("--duration-s", "from 1 to 3600");
  }
  if (!(o.robot_rate_hz >= 1.0 && o.robot_rate_hz <= 2000.0)) {
    return Error::InvalidInput("--robot-rate-hz", "from 1 to 2000");
  }
  if (!(o.camera_rate_hz >= 1.0 && o.camera_rate_hz <= 200.0)) {
    return Error::InvalidInput("--camera-rate-hz", "from 1 to 200");
  }
  if (!(std::abs(o.time_offset_ms) <= 10000.0)) {
    return Error::InvalidInput("--time-offset-ms", "from -10000 to 10000");
  }
  return std::nullopt;
}

// The document with one sample per line: indented throughout, a 30 s stream would be 4 MB.
std::string DocumentText(const json& document) {
  static const char* const kOrder[] = {"name",        "description",  "configuration", "units",
                                       "reference_X", "robot_stream", "camera_stream"};
  std::string text = "{";
  const char* separator = "\n";
  for (const char* key : kOrder) {
    text += separator + std::string("  \"") + key + "\": ";
    separator = ",\n";
    const json& value = document[key];
    if (!value.is_array()) {
      text += value.dump();
      continue;
    }
    text += "[";
    for (std::size_t i = 0; i < value.size(); ++i) {
      // "t" before "pose" (json objects sort their keys), as a person reads a sample.
      text += std::string(i ? ",\n    " : "\n    ") + "{\"t\": " + value[i]["t"].dump() +
              ", \"pose\": " + value[i]["pose"].dump() + "}";
    }
    text += "\n  ]";
  }
  return text + "\n}\n";
}

}  // namespace

json SimulatedStreamDataset(const SimulateStreamOptions& options) {
  StreamScenario scenario;
  scenario.configuration = options.configuration;
  scenario.duration_s = options.duration_s;
  scenario.robot_rate_hz = options.robot_rate_hz;
  scenario.camera_rate_hz = options.camera_rate_hz;
  scenario.time_offset_s = options.time_offset_ms * 1e-3;
  Rng rng(options.seed);
  const SimulatedStream stream = SimulateStream(scenario, rng);

  std::ostringstream description;
  description << "Simulated by handeye simulate stream (seed " << options.seed
              << "): true clock offset " << options.time_offset_ms
              << " ms (robot time = camera time + δ, δ = " << scenario.time_offset_s << " s); "
              << scenario.duration_s << " s, robot " << scenario.robot_rate_hz << " Hz (timestamp"
              << " jitter " << scenario.timestamp_jitter_s * 1e3 << " ms), camera "
              << scenario.camera_rate_hz << " Hz (noise " << scenario.camera_rotation_sigma_deg
              << " deg, " << scenario.camera_translation_sigma_m * 1e3
              << " mm per axis). reference_X is the true X.";
  return {{"name", "simulated stream, " + ConfigurationName(options.configuration)},
          {"description", description.str()},
          {"configuration", ConfigurationName(options.configuration)},
          {"units", {{"length", "m"}, {"angle", "rad"}}},
          {"reference_X", MatrixPose(stream.X)},
          {"robot_stream", Samples(stream.robot)},
          {"camera_stream", Samples(stream.camera)}};
}

int RunSimulateStreamCommand(const SimulateStreamOptions& options, std::ostream& out,
                             std::ostream& err) {
  if (const std::optional<Error> error = OptionError(options)) {
    err << "handeye simulate stream: invalid option " << error->ToString() << "\n";
    return kExitBadInput;
  }
  const std::string text = DocumentText(SimulatedStreamDataset(options));
  if (options.out.empty() || options.out == "-") {
    out << text;
    return kExitOk;
  }
  std::ofstream file(options.out, std::ios::binary | std::ios::trunc);
  if (file) file << text;
  if (file) file.close();
  if (!file) {
    err << "handeye simulate stream: cannot write '" << options.out << "': " << std::strerror(errno)
        << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace handeye
