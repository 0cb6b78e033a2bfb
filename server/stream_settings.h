// A stream session's settings (issue 16): the body's `"pairing": "stream"`, an optional fixed clock
// offset `time_offset_s` (robot time = camera time + δ, seconds) and the alignment limits under
// `"stream": {"max_offset_s", "max_robot_gap_s", "max_samples"}`. They ride in the session's
// free-form solver options as {"stream": {...}}, like the frames and the guidance settings.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "solver/status.h"
#include "solver/stream.h"
#include "storage/records.h"

namespace handeye::server {

// Reads "time_offset_s" and "stream" of a POST /v1/sessions body into `spec` (whose intake is
// already parsed): refused at their path for a session that takes pairs, or out of range.
std::optional<Error> ReadStreamSettings(const nlohmann::json& body, storage::SessionSpec* spec);

// The solver's stream options of a stored session (the defaults for what it does not set).
StreamOptions StreamOptionsOf(const storage::Session& session);

// The session document's "stream": sample counts, the fixed offset (or null) and the limits.
nlohmann::json StreamSettingsJson(const storage::Session& session);

}  // namespace handeye::server
