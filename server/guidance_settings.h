// A session's guidance settings (issue 15): the accuracy target, the view and workspace limits of
// suggested stops, the robot's pose format and the verification test level. Given at session
// creation beside the other settings, kept in the session's free-form solver options
// ({"guidance": {...}}, lengths in the session's unit) and shown in the session document.
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "api/units.h"
#include "solver/pose_forms.h"
#include "solver/status.h"
#include "solver/view.h"

namespace handeye::server {

// 1σ totals (sqrt of the trace of X's rotation / translation covariance).
struct AccuracyTarget {
  double rotation_deg = 0.0;
  double translation_m = 0.0;
};

struct GuidanceSettings {
  std::optional<AccuracyTarget> target;
  ViewSettings view;
  std::optional<Workspace> workspace;
  std::optional<VendorFormat> robot_format;
  double verification_alpha = 0.01;
};

// The keys of a session body this module owns.
inline constexpr const char* kGuidanceKeys[] = {"target", "workspace", "view", "robot_format",
                                                "verification_alpha"};

// The first key of `object` outside `allowed`, as an "unknown field" error at its JSON path.
std::optional<Error> RejectUnknownKeys(const nlohmann::json& object, const std::string& path,
                                       std::initializer_list<const char*> allowed);

// Reads those keys of `body` (absent ones keep their defaults); errors name the JSON path.
Result<GuidanceSettings> ParseGuidance(const nlohmann::json& body, LengthUnit unit);
// The settings as the session document shows them (and as they are stored).
nlohmann::json GuidanceJson(const GuidanceSettings& settings, LengthUnit unit);

// The settings kept in a session's solver options; the defaults when there are none.
GuidanceSettings GuidanceFromOptions(const std::string& options_json, LengthUnit unit);
// Solver options text with the settings written in.
std::string OptionsWithGuidance(const std::string& options_json, const GuidanceSettings& settings,
                                LengthUnit unit);

}  // namespace handeye::server
