// Stream sessions as JSON (issue 16): one stored sample, and the summary the dashboard draws -
// both streams' rates and angular speeds, the camera's shifted onto the robot clock by the
// latest solve's offset.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "solver/stream.h"
#include "storage/records.h"

namespace handeye::server {

// {"index", "t", "pose" (as received), "received_at", "canonical": {"matrix"}}.
nlohmann::json StreamSampleRecordToJson(const storage::StreamSampleRecord& sample);

// The samples of a stored stream as the solver takes them (time order kept).
std::vector<TimedPose> ToTimedPoses(const std::vector<storage::StreamSampleRecord>& samples);

// GET /v1/sessions/{id}/streams: {"robot": {"samples", "first_t", "last_t", "rate_hz"},
// "camera": {...}, "time_offset": the latest solve's or null, "angular_speed": {"t0", "robot":
// [[t - t0, rad/s], ...], "camera": [[t + δ - t0, rad/s], ...]}} with at most kCurvePoints points
// per curve (evenly thinned).
inline constexpr std::size_t kCurvePoints = 600;
nlohmann::json StreamViewJson(const storage::SessionStreams& streams,
                              const std::optional<storage::SolveRecord>& latest);

}  // namespace handeye::server
