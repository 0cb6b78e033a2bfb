// How the settings' enums are spelled: one table per enum, the only place the names are written.
// The HTTP API parses and writes them (api/), the store keeps them as text (storage/), the CLI
// takes them as flags (tools/).
//
// DO NOT CHANGE THE NAMES: they are stored as text in existing databases and are part of the HTTP
// contract (api/openapi.yaml). A new enumerator takes a new name at the end of its table.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "solver/hand_eye.h"
#include "solver/motions.h"
#include "solver/status.h"
#include "solver/units.h"

namespace handeye {

// The names of the N enumerators of `Enum` (numbered 0 .. N-1, in declaration order), and what the
// enum is called in messages ("method").
template <typename Enum, std::size_t N>
struct NameTable {
  std::string_view what;
  std::array<std::string_view, N> names;

  // The name of `value`; a value outside the enum is a bug (std::out_of_range).
  constexpr std::string_view Name(Enum value) const {
    return names.at(static_cast<std::size_t>(value));
  }

  // The enumerator named `name` (exact, case-sensitive), or nullopt.
  constexpr std::optional<Enum> Find(std::string_view name) const {
    for (std::size_t i = 0; i < N; ++i) {
      if (names[i] == name) return static_cast<Enum>(i);
    }
    return std::nullopt;
  }

  // The names quoted for a message: "\"linf\" or \"l2\"", "\"idq\", \"cdq\", \"tsai\" or \"park\"".
  std::string Choices() const {
    std::string choices;
    for (std::size_t i = 0; i < N; ++i) {
      if (i > 0) choices += i + 1 == N ? " or " : ", ";
      choices += '"' + std::string(names[i]) + '"';
    }
    return choices;
  }

  // Find, or InvalidInput with an empty path (callers fill in the field's JSON path):
  // "unknown method 'newton': expected \"idq\", \"cdq\", \"tsai\" or \"park\"".
  Result<Enum> Parse(std::string_view name) const {
    if (const std::optional<Enum> value = Find(name)) return *value;
    return Error::InvalidInput(
        "", "unknown " + std::string(what) + " '" + std::string(name) + "': expected " + Choices());
  }
};

inline constexpr NameTable<Method, 4> kMethodNames{"method", {"idq", "cdq", "tsai", "park"}};
inline constexpr NameTable<TranslationNorm, 2> kTranslationNormNames{"translation norm",
                                                                     {"linf", "l2"}};
inline constexpr NameTable<Configuration, 2> kConfigurationNames{"configuration",
                                                                 {"eye_in_hand", "eye_to_hand"}};
inline constexpr NameTable<Pairing, 2> kPairingNames{"pairing", {"all", "consecutive"}};
inline constexpr NameTable<LengthUnit, 2> kLengthUnitNames{"length unit", {"m", "mm"}};
inline constexpr NameTable<AngleUnit, 2> kAngleUnitNames{"angle unit", {"rad", "deg"}};

}  // namespace handeye
