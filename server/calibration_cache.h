// Rendered bodies of GET .../calibration (issue 18): reading, parsing and writing a stored document
// again costs several times the HTTP exchange, and a controller or dashboard asks for the same
// calibration again and again. A body is kept per session and view (`?include`, `?format`) with
// the ETag it was answered with, until the session's latest calibration may have changed:
//   - whoever stores a solve or deletes a session holds a Change of it around the store call
//     (server/daemon.cc, server/handlers_*.cc): meanwhile its bodies are neither served nor kept,
//     its end drops them, and a render that started (Start) before it is not kept. So a body read
//     before a new solve is never served once the solve is stored;
//   - on a store other processes write (PostgreSQL), whose solves this daemon does not see, a body
//     is served only at the session revision it was rendered at (the caller reads the session).
// Bounded by the bytes it holds, the least recently used body dropped first. Thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "server/lru_map.h"

namespace handeye::server {

class CalibrationBodyCache {
 public:
  static constexpr std::size_t kDefaultMaxBytes = 64u << 20;

  struct Body {
    std::string text;
    std::string content_type;
    std::string etag;
  };
  // Taken before reading what a body is rendered from (Keep refuses it once a Change began).
  using Ticket = std::uint64_t;

  // Holds at most `max_bytes` of bodies; a body over a sixteenth of it is not kept.
  explicit CalibrationBodyCache(std::size_t max_bytes = kDefaultMaxBytes)
      : max_bytes_(max_bytes), entries_(max_bytes) {}

  Ticket Start();
  // The body kept for `session_id`'s `view`; with `revision`, only one rendered at that revision.
  std::optional<Body> Find(const std::string& session_id, const std::string& view,
                           std::optional<std::int64_t> revision = std::nullopt);
  // Keeps `body`, rendered at session `revision` from what was read after `ticket` was taken,
  // unless any session was invalidated since (the next request renders again) or a body of a
  // later revision is kept already.
  void Keep(const std::string& session_id, const std::string& view, Ticket ticket,
            std::int64_t revision, Body body);
  std::size_t bytes();

  // Held while a solve of the session is run and stored, or the session deleted.
  class Change {
   public:
    Change(CalibrationBodyCache& cache, std::string session_id);
    ~Change();
    Change(const Change&) = delete;
    Change& operator=(const Change&) = delete;

   private:
    CalibrationBodyCache& cache_;
    const std::string session_id_;
  };

 private:
  struct Entry {
    std::int64_t revision = 0;
    Body body;
  };
  static std::string Key(const std::string& session_id, const std::string& view);
  static std::size_t SizeOf(const Body& body);
  // A Change begins or ends: drops the session's bodies, and no render started before is kept.
  void Invalidate(const std::string& session_id, int changing);

  const std::size_t max_bytes_;
  std::mutex mutex_;
  LruMap<Entry> entries_;                // by Key(session id, view), each costing its bytes
  Ticket invalidations_ = 0;             // how many Changes began or ended so far
  std::map<std::string, int> changing_;  // sessions with a Change alive, and how many
};

}  // namespace handeye::server
