// Outcomes of store calls: a Status (ok, or a category and a message), and StoreResult<T> (a value
// or a non-ok Status: the project's one Result type, solver/status.h). The server turns a category
// into an HTTP problem in one place (server/problems.h).
#pragma once

#include <string>
#include <utility>

#include "solver/status.h"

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

// Either a T or a non-ok Status: status() is the failure, or Status::Ok() when a value is held.
template <typename T>
using StoreResult = Result<T, Status>;

}  // namespace handeye::storage
