#include "server/stream_solver.h"

#include <chrono>
#include <sstream>

#include "api/calibration_json.h"
#include "api/stream_json.h"
#include "api/units.h"
#include "server/session_json.h"
#include "server/stream_settings.h"
#include "server/stream_view.h"

namespace handeye::server {

using nlohmann::json;
using storage::SessionState;

namespace {

std::string Seconds(double t_s) {
  std::ostringstream text;
  text.precision(15);
  text << t_s;
  return text.str();
}

}  // namespace

Diagnostics StreamReadiness(const storage::SessionStreams& streams) {
  Diagnostics diagnostics;
  const std::size_t robot = streams.robot.size(), camera = streams.camera.size();
  if (robot < kStreamSamplesBeforeSolve || camera < kStreamSamplesBeforeSolve) {
    diagnostics.reason = "needs " + std::to_string(kStreamSamplesBeforeSolve) +
                         " samples of each stream; has " + std::to_string(robot) + " robot and " +
                         std::to_string(camera) + " camera samples";
    return diagnostics;
  }
  const StreamOptions options = StreamOptionsOf(streams.session);
  // Robot time = camera time + δ: the camera span moved by every δ the search may find.
  const double reach = options.fixed_offset_s ? 0.0 : options.max_offset_s;
  const double shift = options.fixed_offset_s.value_or(0.0);
  const double camera_first = streams.camera.front().t_s + shift - reach;
  const double camera_last = streams.camera.back().t_s + shift + reach;
  if (camera_last < streams.robot.front().t_s || camera_first > streams.robot.back().t_s) {
    diagnostics.reason = "the streams do not overlap in time: robot samples from t = " +
                         Seconds(streams.robot.front().t_s) + " s to " +
                         Seconds(streams.robot.back().t_s) +
                         " s, camera samples from t = " + Seconds(streams.camera.front().t_s) +
                         " s to " + Seconds(streams.camera.back().t_s) +
                         " s (do both clocks count seconds from the same epoch?)";
    return diagnostics;
  }
  diagnostics.ready = true;
  return diagnostics;
}

SolveOutcome SolveStreamSession(const storage::SessionStreams& streams,
                                const storage::SolverSettings& settings,
                                const std::optional<WarmStart>& warm) {
  const auto start = std::chrono::steady_clock::now();
  const storage::Session& session = streams.session;
  SolveOutcome outcome;
  const std::vector<TimedPose> robot = ToTimedPoses(streams.robot);
  const std::vector<TimedPose> camera = ToTimedPoses(streams.camera);
  CalibrationOptions options = OptionsFor(session, settings);
  options.pairing = Pairing::kAll;
  options.refinement.warm_start = warm;
  const Result<StreamCalibration> solved =
      CalibrateStream(robot, camera, StreamOptionsOf(session), options);
  if (solved) {
    outcome.state = SessionState::kSolved;
    outcome.next_start = NextStart(solved->calibration);
    outcome.calibration = CalibrationToJson(solved->calibration, session.spec.length_unit,
                                            StreamSampleIds(*solved, camera.size()));
    outcome.calibration["frames"] = FramesToJson(SessionFrames(session));
    AddStreamResult(outcome.calibration, *solved);
  } else {
    outcome.state = SessionStateOfError(solved.error().code);
    outcome.reason = solved.error().message;
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace handeye::server
