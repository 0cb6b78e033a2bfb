// Outcomes of store calls: a Status (ok, or a category and a message), and StoreResult<T> (a value
// or a non-ok Status). The API layer turns a category into an HTTP status in one place.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace handeye::storage {

// What went wrong, by what the caller can do about it.
enum class StorageError {
  kOk = 0,
  kNotFound,     // no such session, pair index or solve number
  kConflict,     // the session changed since the revision the caller named
  kDuplicate,    // a unique key already exists (not used for pair ids: those are reported per pair)
  kCorrupt,      // the file is not a database, fails `PRAGMA quick_check`, or holds a bad row
  kReadOnly,     // the database cannot be written (opened read-only, or the file or medium is)
  kFull,         // the disk or the configured page quota is full (SQLITE_FULL; HTTP 507)
  kIo,           // the file cannot be opened, read or written, or stayed locked past the timeout
  kInvalid,      // the caller's argument is malformed (bad cursor, non-finite pose, bad JSON text)
  kSessionFull,  // the session holds StoreOptions::max_pairs_per_session pairs (HTTP 409)
};

// "not_found", "full", ...: stable names for logs and metrics labels.
const char* StorageErrorName(StorageError code);

class Status {
 public:
  Status() = default;  // ok

  static Status Ok() { return {}; }
  static Status NotFound(std::string message) {
    return {StorageError::kNotFound, std::move(message)};
  }
  static Status Conflict(std::string message) {
    return {StorageError::kConflict, std::move(message)};
  }
  static Status Duplicate(std::string message) {
    return {StorageError::kDuplicate, std::move(message)};
  }
  static Status Corrupt(std::string message) {
    return {StorageError::kCorrupt, std::move(message)};
  }
  static Status ReadOnly(std::string message) {
    return {StorageError::kReadOnly, std::move(message)};
  }
  static Status Full(std::string message) { return {StorageError::kFull, std::move(message)}; }
  static Status Io(std::string message) { return {StorageError::kIo, std::move(message)}; }
  static Status Invalid(std::string message) {
    return {StorageError::kInvalid, std::move(message)};
  }
  static Status SessionFull(std::string message) {
    return {StorageError::kSessionFull, std::move(message)};
  }

  bool ok() const { return code_ == StorageError::kOk; }
  StorageError code() const { return code_; }
  const std::string& message() const { return message_; }
  bool IsNotFound() const { return code_ == StorageError::kNotFound; }
  bool IsConflict() const { return code_ == StorageError::kConflict; }
  bool IsCorrupt() const { return code_ == StorageError::kCorrupt; }
  bool IsReadOnly() const { return code_ == StorageError::kReadOnly; }
  bool IsFull() const { return code_ == StorageError::kFull; }
  bool IsIo() const { return code_ == StorageError::kIo; }
  bool IsInvalid() const { return code_ == StorageError::kInvalid; }
  bool IsSessionFull() const { return code_ == StorageError::kSessionFull; }

  // "ok", or "<category>: <message>".
  std::string ToString() const;

 private:
  Status(StorageError code, std::string message) : code_(code), message_(std::move(message)) {}

  StorageError code_ = StorageError::kOk;
  std::string message_;
};

// Either a T or a non-ok Status. Reading the wrong alternative is a bug and asserts.
template <typename T>
class StoreResult {
 public:
  StoreResult(T value) : state_(std::move(value)) {}        // NOLINT(google-explicit-constructor)
  StoreResult(Status status) : state_(std::move(status)) {  // NOLINT(google-explicit-constructor)
    assert(!std::get<Status>(state_).ok());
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

  // The failure; Status::Ok() when a value is held.
  Status status() const { return ok() ? Status::Ok() : std::get<Status>(state_); }

 private:
  std::variant<T, Status> state_;
};

}  // namespace handeye::storage
