// The previous solve of each session as the start of its next one (issue 18): the refinement's
// X, Y and estimated noise model (solver/refine.h WarmStart: metres, the solver's frames), kept in
// memory with the settings it was solved under. A start is handed out only for the same settings
// key (WarmStartKey, server/session_solver.h), so a solve with another method, norm, noise model,
// constraint or unit starts cold; and it is only ever a start: the refinement compares it with the
// closed form on the current pairs, and the document describes those pairs alone. After a restart
// every session starts cold once. At most `capacity` sessions, the least recently solved dropped
// first (as the status cache, server/status_cache.h). Thread-safe.
#pragma once

#include <cstddef>
#include <mutex>
#include <optional>
#include <string>

#include "server/lru_map.h"
#include "solver/refine.h"

namespace handeye::server {

class WarmStarts {
 public:
  static constexpr std::size_t kDefaultCapacity = 4096;
  explicit WarmStarts(std::size_t capacity = kDefaultCapacity) : entries_(capacity) {}

  // The session's last start if it was solved under `settings_key`.
  std::optional<WarmStart> Get(const std::string& session_id, const std::string& settings_key);
  // Replaces the session's start; it becomes the most recently used.
  void Put(const std::string& session_id, const std::string& settings_key, const WarmStart& start);
  void Forget(const std::string& session_id);
  std::size_t size();

 private:
  struct Entry {
    std::string settings_key;
    WarmStart start;
  };

  std::mutex mutex_;
  LruMap<Entry> entries_;  // by session id
};

}  // namespace handeye::server
