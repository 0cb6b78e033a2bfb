// Solving a stream session (issue 16): its two stored streams -> time-aligned calibration
// (solver/stream.h) -> the calibration document, with the clock offset and the sample counts.
#pragma once

#include "server/session_solver.h"
#include "storage/records.h"

namespace handeye::server {

// Fewest samples of each stream before a stream session is worth solving.
inline constexpr std::size_t kStreamSamplesBeforeSolve = 10;

// Readiness of a stream session: both streams hold kStreamSamplesBeforeSolve and their time spans
// overlap within the session's offset search range. Whether the motion determines X is the solve's
// to say.
Diagnostics StreamReadiness(const storage::SessionStreams& streams);

// The calibration of the streams, as SolveSession does for pairs. The document adds
// "time_offset": {"seconds", "sd", "estimated"} (robot time = camera time + δ) and "stream":
// {"robot_samples", "camera_samples", "used"}; its per-pose rows are the camera samples used (the
// index is the sample's position in time order, the id "t=<its time>"). `warm`: the start of the
// final refinement beside the closed form (solver/refine.h WarmStart).
SolveOutcome SolveStreamSession(const storage::SessionStreams& streams,
                                const storage::SolverSettings& settings,
                                const std::optional<WarmStart>& warm = std::nullopt);

}  // namespace handeye::server
