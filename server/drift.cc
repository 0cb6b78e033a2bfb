#include "server/drift.h"

namespace handeye::server {

Drift DeriveDrift(std::span<const storage::Verdict> verdicts) {
  Drift drift;
  for (const storage::Verdict& v : verdicts) {
    if (drift.state == DriftState::kDrifted) break;
    if (!v.drifted) {
      drift = {};
    } else if (drift.state == DriftState::kSuspected) {
      drift = {DriftState::kDrifted, v.created_at_ms};
    } else {
      drift = {DriftState::kSuspected, v.created_at_ms};
    }
  }
  return drift;
}

const char* DriftStateName(DriftState state) {
  switch (state) {
    case DriftState::kSuspected:
      return "suspected";
    case DriftState::kDrifted:
      return "drifted";
    case DriftState::kNone:
      break;
  }
  return "none";
}

}  // namespace handeye::server
