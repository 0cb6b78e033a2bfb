// Connections between requests, watched by one thread, so that waiting for a request's first
// byte never holds an HTTP worker. cpp-httplib's own loop gives every accepted connection a
// worker for as long as it stays open: 64 idle sockets (or 2,000, from a script) took every
// worker, and /healthz timed out. Here a worker only runs while bytes are there to be read:
// a connection is parked (new, and after each response on a keep-alive connection) until the
// client sends something (then the Ready callback hands it to the workers) or until the idle
// timeout (then it is closed silently, as cpp-httplib's keep-alive timeout did).
//
// It also counts open connections per client address and refuses (Admit) beyond a cap, and it
// keeps connections refused with an answer open until their client closes them (Discard), so
// that the answer is not lost to a reset when unread request bytes arrive.
//
// Thread-safe. One epoll instance; Ready runs on the watching thread and must return at once.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace handeye::server {

class TlsSession;  // server/tls_stream.h

// One accepted connection as it passes between the acceptor, the watcher and the workers.
struct Connection {
  int sock = -1;
  std::string client;               // the peer's numeric address: the per-client cap counts it
  std::size_t requests_left = 0;    // the keep-alive budget (keep_alive_max)
  std::shared_ptr<TlsSession> tls;  // HTTPS: the session, kept across requests; else nullptr
};

class IdleConnections {
 public:
  using Ready = std::function<void(Connection)>;
  using Clock = std::chrono::steady_clock;

  // `ready` gets every parked connection whose client sent bytes (or closed: reading tells).
  IdleConnections(Clock::duration idle_timeout, int max_per_client, Ready ready);
  ~IdleConnections();
  IdleConnections(const IdleConnections&) = delete;
  IdleConnections& operator=(const IdleConnections&) = delete;

  // Counts a new connection from `client`; false, counting nothing, when that address already
  // holds max_per_client open connections.
  bool Admit(const std::string& client);
  // Watches an admitted connection for its next bytes. After Stop(): closes it at once.
  void Park(Connection connection);
  // Closes an admitted connection's socket and uncounts it.
  void Close(const Connection& connection);
  // Watches a refused connection (not admitted; its answer written and its sending side shut)
  // until its client closes it or a second passes, reading and dropping what it sends.
  void Discard(int sock);
  // Closes every watched connection and ends the watching thread. Idempotent.
  void Stop();

  // Connections open now (admitted, parked or being served), for the metrics.
  std::size_t open() const { return open_; }

 private:
  struct Watched {
    Connection connection;
    Clock::time_point deadline;
    bool discard = false;  // refused: drop its bytes until it closes
  };
  void Watch(Watched watched);
  void Loop();
  void CloseExpired(Clock::time_point now);
  void Uncount(const std::string& client);

  const Clock::duration idle_timeout_;
  const int max_per_client_;
  const Ready ready_;
  const int epoll_fd_;
  std::mutex mutex_;
  std::map<int, Watched> watched_;         // by socket
  std::map<std::string, int> per_client_;  // open connections by address
  std::atomic<std::size_t> open_{0};
  std::atomic<bool> stopping_{false};
  bool stopped_ = false;
  std::thread thread_;
};

}  // namespace handeye::server
