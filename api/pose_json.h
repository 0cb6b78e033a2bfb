// Poses as JSON (docs/conventions.md "Pose forms"): parsing every accepted form with field-precise
// errors, and the output shape of X and Y in the calibration document.
//
// Errors are Error::InvalidInput(path, message) where `path` is a JSON pointer (RFC 6901) to the
// offending field, e.g. "/pairs/3/robot/matrix/1/2", and the message says the reason in plain
// words. A missing required field is reported at the path it should have had. These functions
// never throw.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "api/pose_repairs.h"
#include "api/units.h"
#include "solver/geometry.h"
#include "solver/status.h"

namespace handeye {

struct PoseParseOptions {
  // Accept a quaternion of any non-zero norm and normalise it (the `normalize` option);
  // otherwise its norm must be within `tolerance` of 1.
  bool normalize_quaternion = false;
  // The pose tolerance: max |RᵀR - I| of a matrix (whose det must be > 0), its last row's distance
  // from [0, 0, 0, 1], and | |q| - 1 |. Within it a rotation is projected onto the nearest one
  // (polar factor; normalisation) and the repair reported (api/pose_repairs.h); beyond, refused.
  double tolerance = kDefaultPoseTolerance;
};

// Parse one pose. `defaults` are the session's units; a pose's own "length_unit" / "angle_unit"
// override them. The angle unit applies to rotation_vector and euler angles, the length unit to
// translation and the matrix's last column; vendor formats ("format"/"values") fix their own units
// and reject both keys. `path` is the JSON pointer of `j` itself ("" for a document root).
// A translation component beyond 1e4 m after unit conversion is rejected at its own path (no robot
// cell is 10 km across; such a value is garbage or a unit mix-up). Returns T with its translation
// in metres. A repaired rotation is recorded in *repairs (when given).
Result<Pose> ParsePose(const nlohmann::json& j, const Units& defaults, const std::string& path,
                       const PoseParseOptions& options = {}, PoseRepairs* repairs = nullptr);

// {"matrix": 4x4 rows, "translation": [x,y,z], "quaternion": {"w","x","y","z"} (w >= 0),
//  "rotation_vector": [rx,ry,rz] (rad), "length_unit": "m"|"mm"}, lengths in `unit`.
nlohmann::json PoseToJson(const Pose& T, LengthUnit unit);

// {"ur": [...], "kuka": [...], "abb": [...], "fanuc": [...], "yaskawa": [...]}: T in every vendor
// format (each in its own units), for pasting into a robot program.
nlohmann::json VendorFormsJson(const Pose& T);

// JSON pointer helpers: `path` + "/" + escaped key ("~" -> "~0", "/" -> "~1"), or + "/" + index.
std::string JsonPointerChild(const std::string& path, std::string_view key);
std::string JsonPointerChild(const std::string& path, std::size_t index);

// InvalidInput at `path` saying "must be a/an <what>, got <JSON type found>", e.g.
// "must be a string, got number" or "must be an array of 3 numbers, got object".
Error TypeError(const std::string& path, std::string_view what, const nlohmann::json& found);

}  // namespace handeye
