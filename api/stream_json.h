// Stream samples as JSON (issue 16): `{"t": seconds, "pose": POSE}`, t on the sender's clock, POSE
// any pose form of api/pose_json.h in the session's units. The robot stream's poses are
// T_base_flange, the camera stream's T_cam_target.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "api/pose_json.h"
#include "api/units.h"
#include "solver/status.h"
#include "solver/stream.h"

namespace handeye {

// One sample object at `path`. Unknown fields are rejected; "t" must be a finite number. The pose
// comes back in metres, its repaired rotation recorded in *repairs (when given).
Result<TimedPose> ParseStreamSample(const nlohmann::json& sample, const Units& units,
                                    const std::string& path, const PoseParseOptions& options = {},
                                    PoseRepairs* repairs = nullptr);

// An array of sample objects at `path` (a dataset's "robot_stream" / "camera_stream").
Result<std::vector<TimedPose>> ParseStreamSamples(const nlohmann::json& samples, const Units& units,
                                                  const std::string& path,
                                                  const PoseParseOptions& options = {},
                                                  PoseRepairs* repairs = nullptr);

// The longest clock offset a document may fix or search (seconds), as the daemon's
// server/stream_settings.cc: beyond, the streams are not of one run.
inline constexpr double kMaxStreamOffsetSeconds = 10.0;
// Fewer samples than this in a stream cannot form a motion (the stream solver refuses them too).
inline constexpr std::size_t kMinStreamSampleCount = 3;

// A document's optional stream settings onto *options, validated as the daemon validates a stream
// session's (server/stream_settings.cc): "time_offset_s" (the fixed δ, |δ| <= 10 s) and "stream":
// {"max_offset_s" in [0.001, 10], "max_robot_gap_s" in [0.0001, 1], "max_samples" an integer in
// [10, 5000]}. Fields absent leave *options as they are. Errors name the field.
std::optional<Error> ParseStreamSettings(const nlohmann::json& doc, StreamOptions* options);

// Adds what a stream calibration says beyond Calibrate's document: "time_offset": {"seconds",
// "sd", "estimated"} (robot time = camera time + δ, seconds) and "stream": {"robot_samples",
// "camera_samples", "used"}.
void AddStreamResult(nlohmann::json& document, const StreamCalibration& calibration);

// Client ids for CalibrationToJson's per-pose rows of a stream calibration: "t=<camera time>" for
// each camera sample used, by its position in time order.
std::vector<std::string> StreamSampleIds(const StreamCalibration& calibration,
                                         std::size_t camera_samples);

// {"t", "pose"} with the pose in `unit` (PoseToJson).
nlohmann::json StreamSampleToJson(const TimedPose& sample, LengthUnit unit);

}  // namespace handeye
