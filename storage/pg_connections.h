// A pool of PostgreSQL connections that survives the server going away: a connection found
// broken is dropped and a new one is made on a later call; while the server cannot be reached,
// calls fail at once with kIo (the reason libpq gave) and a new connection is tried at most once
// per backoff interval (100 ms, doubling to 5 s), so a down server is not hammered by every HTTP
// request. Internal to storage/.
#pragma once

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <pqxx/connection>
#include <string>
#include <utility>
#include <vector>

#include "storage/status.h"

namespace handeye::storage {

// What every connection of the pool is set up with.
struct PgSessionSettings {
  bool synchronous_commit = true;  // off: a commit may be lost if the server (not we) crashes
  bool read_only = false;          // default_transaction_read_only
  int lock_timeout_ms = 5000;      // how long a statement waits for another daemon's lock
};

class PgConnectionPool {
 public:
  // A connection on loan; given back when the lease ends, or dropped when marked broken.
  class Lease {
   public:
    Lease(PgConnectionPool* pool, std::size_t slot);
    Lease(Lease&& other) noexcept;
    Lease& operator=(Lease&&) = delete;
    ~Lease();
    pqxx::connection& connection();
    void MarkBroken() { broken_ = true; }

   private:
    PgConnectionPool* pool_;
    std::size_t slot_;
    bool broken_ = false;
  };

  // `uri`: a libpq connection URI. Every connection prepares `prepared` (name, SQL). No connection
  // is made before the first Acquire.
  PgConnectionPool(std::string uri, PgSessionSettings settings, int size,
                   std::vector<std::pair<std::string, std::string>> prepared = {});
  ~PgConnectionPool();
  PgConnectionPool(const PgConnectionPool&) = delete;
  PgConnectionPool& operator=(const PgConnectionPool&) = delete;

  // Waits while every connection is on loan; kIo when a connection is needed and cannot be made.
  StoreResult<Lease> Acquire();

 private:
  using Clock = std::chrono::steady_clock;
  // Connects with the settings applied; throws what libpqxx throws.
  std::unique_ptr<pqxx::connection> Connect() const;
  void Return(std::size_t slot, bool broken);

  const std::string uri_;
  const PgSessionSettings settings_;
  const std::vector<std::pair<std::string, std::string>> prepared_;
  std::mutex mutex_;
  std::condition_variable available_;
  std::vector<std::unique_ptr<pqxx::connection>> slots_;  // null: not connected (yet, or again)
  std::vector<std::size_t> idle_;                         // guarded by mutex_: slots not on loan
  // Guarded by mutex_: the reconnect backoff.
  Clock::time_point next_attempt_{};
  Clock::duration backoff_{};
  std::string last_failure_;
};

}  // namespace handeye::storage
