#include "server/stream_view.h"

#include "server/http_util.h"

namespace handeye::server {

using nlohmann::json;

namespace {

json MatrixJson(const Pose& T) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  return {{"matrix", rows}};
}

json StreamSummary(const std::vector<storage::StreamSampleRecord>& samples) {
  if (samples.empty()) {
    return {{"samples", 0}, {"first_t", nullptr}, {"last_t", nullptr}, {"rate_hz", nullptr}};
  }
  const double first = samples.front().t_s, last = samples.back().t_s;
  const double span = last - first;
  return {{"samples", samples.size()},
          {"first_t", first},
          {"last_t", last},
          {"rate_hz",
           span > 0.0 ? json(static_cast<double>(samples.size() - 1) / span) : json(nullptr)}};
}

// The curve thinned to at most kCurvePoints, times shifted by `shift_s`.
json CurveJson(const std::vector<AngularSpeedSample>& curve, double shift_s) {
  json points = json::array();
  const std::size_t step = curve.size() / kCurvePoints + 1;
  for (std::size_t i = 0; i < curve.size(); i += step) {
    points.push_back({curve[i].t_s + shift_s, curve[i].rad_per_s});
  }
  return points;
}

}  // namespace

json StreamSampleRecordToJson(const storage::StreamSampleRecord& sample) {
  const json received = json::parse(sample.received_json, nullptr, false);
  return {{"index", sample.index},
          {"t", sample.t_s},
          {"pose", received.is_object() ? received.value("pose", json()) : json()},
          {"received_at", FormatTime(sample.received_at_ms)},
          {"canonical", MatrixJson(sample.pose)}};
}

std::vector<TimedPose> ToTimedPoses(const std::vector<storage::StreamSampleRecord>& samples) {
  std::vector<TimedPose> poses;
  poses.reserve(samples.size());
  for (const storage::StreamSampleRecord& sample : samples) {
    poses.push_back({sample.t_s, sample.pose});
  }
  return poses;
}

json StreamViewJson(const storage::SessionStreams& streams,
                    const std::optional<storage::SolveRecord>& latest) {
  json time_offset = nullptr;
  if (latest) {
    const json doc = json::parse(latest->calibration_json, nullptr, false);
    if (doc.is_object() && doc.contains("time_offset")) time_offset = doc["time_offset"];
  }
  const double offset_s =
      time_offset.is_object() ? time_offset.value("seconds", 0.0) : 0.0;  // robot = camera + δ
  double t0 = 0.0;
  if (!streams.robot.empty()) {
    t0 = streams.robot.front().t_s;
  } else if (!streams.camera.empty()) {
    t0 = streams.camera.front().t_s + offset_s;
  }
  const std::vector<TimedPose> robot = ToTimedPoses(streams.robot);
  const std::vector<TimedPose> camera = ToTimedPoses(streams.camera);
  return {{"robot", StreamSummary(streams.robot)},
          {"camera", StreamSummary(streams.camera)},
          {"time_offset", time_offset},
          {"angular_speed",
           {{"t0", t0},
            {"robot", CurveJson(AngularSpeedCurve(robot), -t0)},
            {"camera", CurveJson(AngularSpeedCurve(camera), offset_s - t0)}}}};
}

}  // namespace handeye::server
