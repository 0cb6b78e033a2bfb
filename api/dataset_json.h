// The dataset document (docs/conventions.md "Documents and the command line"), the input of
// `handeye solve`, and the pair shape shared with the HTTP API:
//
//   {"configuration": "eye_in_hand"|"eye_to_hand",
//    "units": {"length": "m"|"mm", "angle": "rad"|"deg"},     optional
//    "pairing": "all"|"consecutive",                          optional, default "all"
//    "noise": "auto"|{"camera": {...}, "robot": {...}},       optional (api/noise_json.h)
//    "frames": {"base", "flange", "camera", "target"},        optional, for exports (api/frames.h)
//    "pairs": [{"robot": POSE, "camera": POSE, "id"?: string, "timestamp"?: string|number}, ...],
//      or, a stream dataset (issue 16), instead of "pairs":
//    "robot_stream": [{"t": seconds, "pose": POSE}, ...],     T_base_flange on the robot's clock
//    "camera_stream": [{"t": seconds, "pose": POSE}, ...],    T_cam_target on the camera's clock
//    "time_offset_s"?: δ,                                     fixes robot time = camera time + δ
//    "stream"?: {"max_offset_s", "max_robot_gap_s", "max_samples"}   (api/stream_json.h)
//    "constraints"?: {"x_translation_along_axis"|"y_translation_along_axis": v}   four-axis data
//                                                             (api/constraints_json.h)
//    "name"?, "description"?, "reference_X"?                  metadata, accepted and ignored}
//
// Exactly one of "pairs" or both streams; "time_offset_s" and "stream" only with the streams.
//
// Errors are InvalidInput with the JSON pointer of the offending field (see api/pose_json.h); a
// missing required field is reported at the path it should have had, e.g. "/configuration".
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "api/frames.h"
#include "api/noise_json.h"
#include "api/pose_json.h"
#include "api/units.h"
#include "solver/four_axis.h"
#include "solver/motions.h"
#include "solver/status.h"
#include "solver/stream.h"

namespace handeye {

struct Dataset {
  Configuration configuration = Configuration::kEyeInHand;
  Pairing pairing = Pairing::kAll;
  Units units;
  std::vector<PosePair> pairs;   // in document order; PosePair::index = position; metres
  std::vector<std::string> ids;  // one per pair; "" when the pair has no "id"
  AxisConstraint constraint;     // metres; kNone when the document has none
  NoiseSpec noise;               // "auto" unless the document fixes components
  PoseRepairs repairs;           // the rotations intake projected (api/pose_repairs.h)
  Frames frames;                 // the cell's frame names, for exports
  // A stream dataset: `pairs` and `ids` empty, the samples in document order, metres.
  bool has_streams = false;
  std::vector<TimedPose> robot_stream;   // T_base_flange, robot clock
  std::vector<TimedPose> camera_stream;  // T_cam_target, camera clock
  StreamOptions stream;                  // defaults, then "time_offset_s" and "stream"
};

// "eye_in_hand" / "eye_to_hand" and "all" / "consecutive". Errors have an empty path.
Result<Configuration> ParseConfiguration(std::string_view name);
std::string ConfigurationName(Configuration configuration);
Result<Pairing> ParsePairing(std::string_view name);
std::string PairingName(Pairing pairing);

// {"length": "m"|"mm", "angle": "rad"|"deg"}, both optional (metres, radians).
Result<Units> ParseUnits(const nlohmann::json& j, const std::string& path);

// One pair object at `path`; `index` becomes PosePair::index. The "id" (a non-empty string) goes to
// *id_out if given ("" when absent); "timestamp" (string or finite number) is validated and
// dropped. Unknown fields are rejected. Repaired rotations are recorded in *repairs (when given).
Result<PosePair> ParsePairJson(const nlohmann::json& pair, const Units& units,
                               const std::string& path, int index, std::string* id_out,
                               const PoseParseOptions& options = {},
                               PoseRepairs* repairs = nullptr);

// The whole document. Ids must be unique within it.
Result<Dataset> ParseDataset(const nlohmann::json& doc, const PoseParseOptions& options = {});

// Parse JSON text, then the document. A syntax error is InvalidInput with path "" and a message
// naming the byte position, e.g. "invalid JSON at byte 17: ...".
Result<Dataset> ParseDatasetText(std::string_view text, const PoseParseOptions& options = {});

}  // namespace handeye
