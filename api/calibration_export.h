// A calibration document written for the tools a cell uses: OpenCV FileStorage YAML, a ROS tf YAML
// (with the equivalent static_transform_publisher line), a URDF fixed joint, and a summary for a
// person. Every writer reads the calibration document (api/calibration_json.h), so the daemon
// exports a stored solve exactly as `handeye solve` exports a fresh one. Frame names come from the
// document's "frames" (api/frames.h). Machine formats write numbers with 17 significant digits
// (they read back to the same double).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "solver/status.h"

namespace handeye {

enum class ExportFormat { kJson, kSummary, kOpenCv, kRos, kUrdf };

// "json" | "summary" | "opencv" | "ros" | "urdf"; errors have an empty path.
Result<ExportFormat> ParseExportFormat(std::string_view name);
// The HTTP Content-Type of each format.
const char* ExportContentType(ExportFormat format);

// The document in `format` (not kJson: the caller dumps the JSON as it wants). Errors when the
// document lacks X or Y (a document not written by CalibrationToJson).
//
// - opencv: `%YAML:1.0` with X and Y (4x4 !!opencv-matrix, dt d, translations in the document's
//   length unit), R_X (3x3), t_X (3x1), configuration, length_unit, rotation_rms_deg,
//   translation_rms (per motion), parent_frame and child_frame of X.
// - ros: parent_frame, child_frame, translation {x, y, z} in metres, rotation {x, y, z, w} of X,
//   and the `ros2 run tf2_ros static_transform_publisher ...` line as a comment.
// - urdf: a robot with the two links and the fixed joint between them, origin xyz in metres and
//   rpy in radians (URDF's fixed-axis roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll)).
// - summary: X as matrix, quaternion and translation in mm, the residual RMS in degrees and mm,
//   flagged stops, warnings and the uncertainty.
Result<std::string> ExportCalibration(const nlohmann::json& document, ExportFormat format);

}  // namespace handeye
