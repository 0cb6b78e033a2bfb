#include "api/frames.h"

#include <array>
#include <utility>

#include "api/pose_json.h"

namespace handeye {

namespace {

constexpr std::size_t kMaxFrameName = 100;

bool SafeFrameName(const std::string& name) {
  for (unsigned char c : name) {
    if (c <= ' ' || c == '"' || c == '\'' || c == '<' || c == '>' || c == '&' || c == '\\' ||
        c == 0x7f) {
      return false;
    }
  }
  return true;
}

std::array<std::pair<const char*, std::string Frames::*>, 4> Fields() {
  return {{{"base", &Frames::base},
           {"flange", &Frames::flange},
           {"camera", &Frames::camera},
           {"target", &Frames::target}}};
}

}  // namespace

Result<Frames> ParseFrames(const nlohmann::json& j, const std::string& path) {
  if (!j.is_object())
    return TypeError(path, "object {\"base\", \"flange\", \"camera\", \"target\"}", j);
  Frames frames;
  for (const auto& [key, value] : j.items()) {
    const std::string field = JsonPointerChild(path, key);
    std::string Frames::*member = nullptr;
    for (const auto& [name, pointer] : Fields()) {
      if (key == name) member = pointer;
    }
    if (member == nullptr) return Error::InvalidInput(field, "unknown field '" + key + "'");
    if (!value.is_string()) return TypeError(field, "string", value);
    const std::string name = value.get<std::string>();
    if (name.empty() || name.size() > kMaxFrameName || !SafeFrameName(name)) {
      return Error::InvalidInput(field,
                                 "must be a frame name of 1 to 100 characters without white space, "
                                 "quotes, backslashes, '<', '>' or '&'");
    }
    frames.*member = name;
  }
  return frames;
}

nlohmann::json FramesToJson(const Frames& frames) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, member] : Fields()) out[name] = frames.*member;
  return out;
}

Frames FramesOfDocument(const nlohmann::json& document) {
  if (!document.is_object() || !document.contains("frames")) return {};
  Result<Frames> frames = ParseFrames(document["frames"], "/frames");
  return frames ? *frames : Frames{};
}

const std::string& ParentFrameOfX(const Frames& frames, Configuration configuration) {
  return configuration == Configuration::kEyeInHand ? frames.flange : frames.base;
}

}  // namespace handeye
