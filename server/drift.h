// A session's drift state (issue 15), derived from the verdicts of the verifications tested
// against its latest solve, in order: one drifted verdict makes it "suspected", a second in a row
// "drifted" (which stays until a new solve); a consistent verdict resets "suspected" to "none".
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "storage/records.h"

namespace handeye::server {

enum class DriftState { kNone, kSuspected, kDrifted };

struct Drift {
  DriftState state = DriftState::kNone;
  std::optional<std::int64_t> since_ms;  // when the state began; none for kNone
};

Drift DeriveDrift(std::span<const storage::Verdict> verdicts);
const char* DriftStateName(DriftState state);  // "none" | "suspected" | "drifted"

}  // namespace handeye::server
