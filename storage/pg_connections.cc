#include "storage/pg_connections.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <pqxx/connection>

#include "storage/pg_error.h"

namespace handeye::storage {
namespace {

constexpr std::chrono::milliseconds kFirstBackoff{100};
constexpr std::chrono::milliseconds kLongestBackoff{5000};

// libpqxx 6.4 builds a function-local static table (its encoding names) while a
// connection is set up. The guard's fast path is compiled into the library, which
// ThreadSanitizer does not instrument, so two first connections made at once read
// as a data race. The process's first connection is therefore made alone, and every
// later one starts after it, ordered by `first_connection_made`.
std::mutex first_connection_mutex;
std::atomic<bool> first_connection_made{false};

template <typename ConnectFn>
auto ConnectOrderedAfterTheFirst(const ConnectFn& connect) {
  if (first_connection_made.load(std::memory_order_acquire)) return connect();
  const std::lock_guard<std::mutex> lock(first_connection_mutex);
  auto connection = connect();  // a throw leaves the next caller to be the first
  first_connection_made.store(true, std::memory_order_release);
  return connection;
}

}  // namespace

PgConnectionPool::Lease::Lease(PgConnectionPool* pool, std::size_t slot)
    : pool_(pool), slot_(slot) {}

PgConnectionPool::Lease::Lease(Lease&& other) noexcept
    : pool_(other.pool_), slot_(other.slot_), broken_(other.broken_) {
  other.pool_ = nullptr;
}

PgConnectionPool::Lease::~Lease() {
  if (pool_ != nullptr) pool_->Return(slot_, broken_);
}

pqxx::connection& PgConnectionPool::Lease::connection() { return *pool_->slots_[slot_]; }

PgConnectionPool::PgConnectionPool(std::string uri, PgSessionSettings settings, int size,
                                   std::vector<std::pair<std::string, std::string>> prepared)
    : uri_(std::move(uri)), settings_(settings), prepared_(std::move(prepared)) {
  const auto n = static_cast<std::size_t>(std::max(1, size));
  slots_.resize(n);
  for (std::size_t i = n; i-- > 0;) idle_.push_back(i);
}

PgConnectionPool::~PgConnectionPool() = default;

std::unique_ptr<pqxx::connection> PgConnectionPool::Connect() const {
  return ConnectOrderedAfterTheFirst([this] {
    auto connection = std::make_unique<pqxx::connection>(uri_);
    // set_variable, not a raw SET: libpqxx restores these should it ever reconnect by itself.
    connection->set_variable("synchronous_commit", settings_.synchronous_commit ? "on" : "off");
    connection->set_variable("lock_timeout",
                             std::to_string(std::max(0, settings_.lock_timeout_ms)));
    if (settings_.read_only) connection->set_variable("default_transaction_read_only", "on");
    for (const auto& [name, sql] : prepared_) connection->prepare(name, sql);
    return connection;
  });
}

StoreResult<PgConnectionPool::Lease> PgConnectionPool::Acquire() {
  std::unique_lock<std::mutex> lock(mutex_);
  available_.wait(lock, [this] { return !idle_.empty(); });
  const std::size_t slot = idle_.back();
  idle_.pop_back();
  if (slots_[slot] != nullptr && slots_[slot]->is_open()) return Lease(this, slot);
  slots_[slot].reset();
  const auto give_back = [&](Status failure) {  // with the lock held
    idle_.push_back(slot);
    available_.notify_one();
    return failure;
  };
  if (Clock::now() < next_attempt_) {
    const auto wait =
        std::chrono::duration_cast<std::chrono::milliseconds>(next_attempt_ - Clock::now());
    return give_back(Status::Io("PostgreSQL unreachable: " + last_failure_ + " (next attempt in " +
                                std::to_string(wait.count()) + " ms)"));
  }
  lock.unlock();  // connecting takes a round trip or a timeout: other calls go on meanwhile
  std::unique_ptr<pqxx::connection> connection;
  Status failure;
  try {
    connection = Connect();
  } catch (const std::exception& e) {
    failure = StatusFromPgException(e, "connect");
  }
  lock.lock();
  if (connection != nullptr) {
    slots_[slot] = std::move(connection);
    backoff_ = Clock::duration::zero();
    next_attempt_ = Clock::time_point{};
    return Lease(this, slot);
  }
  backoff_ = backoff_ == Clock::duration::zero()
                 ? Clock::duration(kFirstBackoff)
                 : std::min<Clock::duration>(2 * backoff_, kLongestBackoff);
  next_attempt_ = Clock::now() + backoff_;
  constexpr std::string_view kPrefix = "PostgreSQL unreachable: ";
  last_failure_ = failure.message();
  if (last_failure_.rfind(kPrefix, 0) == 0) last_failure_.erase(0, kPrefix.size());
  return give_back(failure.IsIo() ? Status::Io(std::string(kPrefix) + last_failure_) : failure);
}

void PgConnectionPool::Return(std::size_t slot, bool broken) {
  std::unique_ptr<pqxx::connection> dropped;  // closed outside the lock
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (broken) dropped = std::move(slots_[slot]);
    idle_.push_back(slot);
  }
  available_.notify_one();
}

}  // namespace handeye::storage
