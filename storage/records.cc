#include "storage/records.h"

#include <array>
#include <utility>

#include "storage/status.h"

namespace handeye::storage {
namespace {

// One table per enum: the stored and spoken names, in enumerator order.
constexpr std::array<std::string_view, 7> kStateNames = {
    "collecting", "ready", "solving", "solved", "degenerate", "failed", "inconsistent"};
constexpr std::array<std::string_view, 2> kTriggerNames = {"auto", "manual"};
constexpr std::array<std::string_view, 2> kConfigurationNames = {"eye_in_hand", "eye_to_hand"};
constexpr std::array<std::string_view, 2> kPairingNames = {"all", "consecutive"};
constexpr std::array<std::string_view, 2> kIntakeNames = {"pairs", "stream"};
constexpr std::array<std::string_view, 2> kStreamKindNames = {"robot", "camera"};

template <typename Enum, std::size_t N>
std::string_view NameOf(const std::array<std::string_view, N>& names, Enum value) {
  return names.at(static_cast<std::size_t>(value));
}

template <typename Enum, std::size_t N>
std::optional<Enum> Parse(const std::array<std::string_view, N>& names, std::string_view name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

}  // namespace

std::string_view SessionStateName(SessionState state) { return NameOf(kStateNames, state); }
std::optional<SessionState> ParseSessionState(std::string_view name) {
  return Parse<SessionState>(kStateNames, name);
}
std::string_view SolveTriggerName(SolveTrigger trigger) { return NameOf(kTriggerNames, trigger); }
std::optional<SolveTrigger> ParseSolveTrigger(std::string_view name) {
  return Parse<SolveTrigger>(kTriggerNames, name);
}
std::string_view ConfigurationName(Configuration configuration) {
  return NameOf(kConfigurationNames, configuration);
}
std::optional<Configuration> ParseConfiguration(std::string_view name) {
  return Parse<Configuration>(kConfigurationNames, name);
}
std::string_view PairingName(Pairing pairing) { return NameOf(kPairingNames, pairing); }
std::optional<Pairing> ParsePairing(std::string_view name) {
  return Parse<Pairing>(kPairingNames, name);
}

std::string_view IntakeName(Intake intake) { return NameOf(kIntakeNames, intake); }
std::optional<Intake> ParseIntake(std::string_view name) {
  return Parse<Intake>(kIntakeNames, name);
}
std::string_view StreamKindName(StreamKind kind) { return NameOf(kStreamKindNames, kind); }
std::optional<StreamKind> ParseStreamKind(std::string_view name) {
  return Parse<StreamKind>(kStreamKindNames, name);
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
