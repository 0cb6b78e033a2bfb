// `handeye solve` on a stream dataset (issue 16): the stream options from the document and the
// flags, CalibrateStream on the document's streams, and what the stream adds to the output.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "api/dataset_json.h"
#include "solver/status.h"
#include "solver/stream.h"
#include "tools/solve_command.h"

namespace handeye {

// The document's stream options overridden by --time-offset-s / --max-offset-s, in the ranges the
// document's fields have; the error names the flag.
Result<StreamOptions> StreamOptionsFor(const Dataset& dataset, const SolveCommandOptions& options);

// CalibrateStream on the dataset's streams, its error paths ("/streams/robot/3/t_s") re-homed at
// the dataset's fields ("/robot_stream/3/t").
Result<StreamCalibration> SolveStreams(const Dataset& dataset, const StreamOptions& stream,
                                       const CalibrationOptions& options);

// The calibration document of a stream solve: per-pose rows named by camera time ("t=..."), then
// "time_offset" and "stream" (api/stream_json.h).
nlohmann::json StreamCalibrationDocument(const StreamCalibration& calibration,
                                         const Dataset& dataset);

// The lines the summary export adds for a stream solve: the clock offset and the samples used.
std::string StreamSummaryText(const StreamCalibration& calibration);

}  // namespace handeye
