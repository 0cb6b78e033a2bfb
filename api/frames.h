// The frame names of a cell, for exports (ROS tf, URDF, OpenCV): a session's or dataset's
// `frames: {base, flange, camera, target}`. X is flange -> camera eye-in-hand (T_flange_camera) and
// base -> camera eye-to-hand (T_base_camera).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "solver/motions.h"
#include "solver/status.h"

namespace handeye {

struct Frames {
  std::string base = "base_link";
  std::string flange = "tool0";
  std::string camera = "camera_optical_frame";
  std::string target = "target";
};

// {"base"?, "flange"?, "camera"?, "target"?}: non-empty strings of at most 100 characters without
// quotes, angle brackets, ampersands or white space (they go into YAML, XML and shell lines);
// absent keys keep their defaults. Errors name the field.
Result<Frames> ParseFrames(const nlohmann::json& j, const std::string& path);
// Every key, defaults included.
nlohmann::json FramesToJson(const Frames& frames);
// The document's "frames" (defaults when absent or malformed: it was validated when stored).
Frames FramesOfDocument(const nlohmann::json& document);

// X's parent frame: the flange eye-in-hand, the base eye-to-hand; its child is the camera.
const std::string& ParentFrameOfX(const Frames& frames, Configuration configuration);

}  // namespace handeye
