// Stream samples as JSON (issue 16): `{"t": seconds, "pose": POSE}`, t on the sender's clock, POSE
// any pose form of api/pose_json.h in the session's units. The robot stream's poses are
// T_base_flange, the camera stream's T_cam_target.
#pragma once

#include <nlohmann/json.hpp>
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
