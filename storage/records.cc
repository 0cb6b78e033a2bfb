#include "storage/records.h"

#include "solver/setting_names.h"
#include "storage/status.h"

namespace handeye::storage {
namespace {

// The store's own enums' names (the settings' are in solver/setting_names.h).
constexpr NameTable<SessionState, 7> kStateNames{
    "state", {"collecting", "ready", "solving", "solved", "degenerate", "failed", "inconsistent"}};
constexpr NameTable<SolveTrigger, 2> kTriggerNames{"solve trigger", {"auto", "manual"}};
constexpr NameTable<Intake, 2> kIntakeNames{"intake", {"pairs", "stream"}};
constexpr NameTable<StreamKind, 2> kStreamKindNames{"stream kind", {"robot", "camera"}};

}  // namespace

std::string_view SessionStateName(SessionState state) { return kStateNames.Name(state); }
std::optional<SessionState> ParseSessionState(std::string_view name) {
  return kStateNames.Find(name);
}
std::string_view SolveTriggerName(SolveTrigger trigger) { return kTriggerNames.Name(trigger); }
std::optional<SolveTrigger> ParseSolveTrigger(std::string_view name) {
  return kTriggerNames.Find(name);
}
std::string_view IntakeName(Intake intake) { return kIntakeNames.Name(intake); }
std::optional<Intake> ParseIntake(std::string_view name) { return kIntakeNames.Find(name); }
std::string_view StreamKindName(StreamKind kind) { return kStreamKindNames.Name(kind); }
std::optional<StreamKind> ParseStreamKind(std::string_view name) {
  return kStreamKindNames.Find(name);
}

const char* StorageErrorName(StorageError code) {
  switch (code) {
    case StorageError::kOk:
      return "ok";
    case StorageError::kNotFound:
      return "not_found";
    case StorageError::kConflict:
      return "conflict";
    case StorageError::kDuplicate:
      return "duplicate";
    case StorageError::kCorrupt:
      return "corrupt";
    case StorageError::kReadOnly:
      return "read_only";
    case StorageError::kFull:
      return "full";
    case StorageError::kIo:
      return "io";
    case StorageError::kInvalid:
      return "invalid";
    case StorageError::kSessionFull:
      return "session_full";
  }
  return "unknown";
}

std::string Status::ToString() const {
  return ok() ? "ok" : std::string(StorageErrorName(code_)) + ": " + message_;
}

}  // namespace handeye::storage
