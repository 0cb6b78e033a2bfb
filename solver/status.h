// Result values for fallible solver and parser calls: a value, or an Error that says what went
// wrong.
#pragma once

#include <cassert>
#include <concepts>
#include <string>
#include <utility>
#include <variant>

namespace handeye {

enum class ErrorCode {
  kInvalidInput,  // malformed or out-of-range input; `path` names the field (JSON path)
  kDegenerate,    // the data cannot determine X; `message` says what motion is missing
  kNumerical,     // a numerical step failed (e.g. the LP solver did not reach optimality)
  kInconsistent,  // the two sides cannot describe one rig (e.g. a length-unit mistake); `message`
                  // names the likely mistake
};

struct Error {
  ErrorCode code;
  std::string message;
  std::string
      path;  // JSON path of the offending field, e.g. "/pairs/3/robot/matrix/1/2"; may be empty

  static Error InvalidInput(std::string path, std::string message) {
    return {ErrorCode::kInvalidInput, std::move(message), std::move(path)};
  }
  static Error Degenerate(std::string message) {
    return {ErrorCode::kDegenerate, std::move(message), {}};
  }
  static Error Numerical(std::string message) {
    return {ErrorCode::kNumerical, std::move(message), {}};
  }
  static Error Inconsistent(std::string message) {
    return {ErrorCode::kInconsistent, std::move(message), {}};
  }
  // "path: message", or the message alone when there is no path.
  std::string ToString() const { return path.empty() ? message : path + ": " + message; }
};

// An error type with an ok state (storage::Status): default-constructed it means success.
template <typename E>
concept HasOkState = std::default_initializable<E> && requires(const E& e) {
  { e.ok() } -> std::convertible_to<bool>;
};

// Either a T or an E (by default the solver's Error; the store uses storage::Status, see
// storage::StoreResult). An E with an ok state must not be ok here. Accessing the wrong
// alternative is a bug and asserts.
template <typename T, typename E = Error>
class Result {
 public:
  Result(T value) : state_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(E error) : state_(std::move(error)) {   // NOLINT(google-explicit-constructor)
    if constexpr (HasOkState<E>) assert(!std::get<E>(state_).ok());
  }

  bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }

  const T& value() const& {
    assert(ok());
    return std::get<T>(state_);
  }
  T& value() & {
    assert(ok());
    return std::get<T>(state_);
  }
  T&& value() && {
    assert(ok());
    return std::get<T>(std::move(state_));
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  const E& error() const {
    assert(!ok());
    return std::get<E>(state_);
  }

  // For an E with an ok state: the failure, or E() (ok) when a value is held.
  E status() const requires HasOkState<E> { return ok() ? E() : std::get<E>(state_); }

 private:
  std::variant<T, E> state_;
};

}  // namespace handeye
