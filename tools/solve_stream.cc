#include "tools/solve_stream.h"

#include <cmath>
#include <cstdio>
#include <string_view>

#include "api/calibration_json.h"
#include "api/stream_json.h"

namespace handeye {

namespace {

// `path` with `from` at its start replaced by `to` (unchanged otherwise).
std::string Rehome(const std::string& path, std::string_view from, std::string_view to) {
  if (path.compare(0, from.size(), from) != 0) return path;
  return std::string(to) + path.substr(from.size());
}

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

}  // namespace

Result<StreamOptions> StreamOptionsFor(const Dataset& dataset, const SolveCommandOptions& options) {
  StreamOptions stream = dataset.stream;
  if (options.time_offset_s) {
    const double offset = *options.time_offset_s;
    if (!(std::isfinite(offset) && std::abs(offset) <= kMaxStreamOffsetSeconds)) {
      return Error::InvalidInput("", "--time-offset-s: must be a number of seconds from -10 to 10");
    }
    stream.fixed_offset_s = offset;
  }
  if (options.max_offset_s) {
    const double bound = *options.max_offset_s;
    if (!(std::isfinite(bound) && bound >= 0.001 && bound <= kMaxStreamOffsetSeconds)) {
      return Error::InvalidInput("",
                                 "--max-offset-s: must be a number of seconds from 0.001 to 10");
    }
    stream.max_offset_s = bound;
  }
  return stream;
}

Result<StreamCalibration> SolveStreams(const Dataset& dataset, const StreamOptions& stream,
                                       const CalibrationOptions& options) {
  Result<StreamCalibration> solved =
      CalibrateStream(dataset.robot_stream, dataset.camera_stream, stream, options);
  if (solved || solved.error().code != ErrorCode::kInvalidInput) return solved;
  // The solver names its inputs /streams/robot and /streams/camera, a sample's time "t_s".
  Error e = solved.error();
  e.path = Rehome(Rehome(e.path, "/streams/robot", "/robot_stream"), "/streams/camera",
                  "/camera_stream");
  if (e.path.size() >= 4 && e.path.compare(e.path.size() - 4, 4, "/t_s") == 0) {
    e.path.resize(e.path.size() - 2);
  }
  return e;
}

nlohmann::json StreamCalibrationDocument(const StreamCalibration& calibration,
                                         const Dataset& dataset) {
  nlohmann::json document =
      CalibrationToJson(calibration.calibration, dataset.units.length,
                        StreamSampleIds(calibration, dataset.camera_stream.size()));
  AddStreamResult(document, calibration);
  return document;
}

std::string StreamSummaryText(const StreamCalibration& calibration) {
  const TimeOffset& offset = calibration.time_offset;
  std::string text =
      "Clock offset (robot time = camera time + offset): " + Format("%.3f", offset.seconds * 1e3) +
      " ms";
  text += offset.estimated ? ", estimated, 1 sigma " + Format("%.3f", offset.sd * 1e3) + " ms\n"
                           : ", fixed (not estimated)\n";
  text += "Stream samples: " + std::to_string(calibration.counts.used) + " of " +
          std::to_string(calibration.counts.camera_samples) + " camera samples used, " +
          std::to_string(calibration.counts.robot_samples) + " robot samples\n";
  return text;
}

}  // namespace handeye
