// Per-motion residuals formed again on request (issue 18). The daemon stores a pose session's
// calibration document without "residuals.per_motion" (one row per motion: about 1 KB per pair at
// 20 stops, 1.2 MB at 169) and rebuilds the rows for `?include=motions` from what the document
// says it was solved on:
//   - the pairs its per-pose rows list, by index: a stored pair is never changed or removed, only
//     excluded, included again or followed by new ones, so the indices name the solve's data
//     exactly, whatever happened to the session since;
//   - the motions Calibrate forms and keeps from them (solver/calibrate.h CalibrationMotions and
//     UsableMotions: deterministic for given pairs and settings, which a session never changes);
//   - X as stored.
// The rebuilt rows must reproduce the document's own motion figures (motions_used and the
// rms/mean/max of residuals.rotation_deg and .translation). When they do not (a pair gone, another
// version's motion selection) they are refused: a result never describes other data than it says.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>

#include "storage/records.h"

namespace handeye::server {

// True for a stored document whose per-motion rows were left out (to be rebuilt): a calibration
// with per-pose rows and no "per_motion". Documents stored with their rows (by older versions, and
// stream sessions', whose pairs are interpolated and not stored) and pruned summaries are false.
bool NeedsMotionResiduals(const nlohmann::json& document);

// The text the daemon stores for a solved document of a session taking `intake`: without the
// per-motion rows for pose sessions, the document as it is for stream sessions. `document` is
// unchanged on return.
std::string StoredCalibrationText(nlohmann::json& document, storage::Intake intake);

// The per-motion rows of `document` (a stored solve of `session`), rebuilt from `pairs` (the
// session's stored pairs in index order, excluded ones included); std::nullopt with *why set (for
// a person) when the solve's data cannot be reconstructed.
std::optional<nlohmann::json> RebuildMotionResiduals(const storage::Session& session,
                                                     std::span<const storage::PairRecord> pairs,
                                                     const nlohmann::json& document,
                                                     std::string* why);

}  // namespace handeye::server
