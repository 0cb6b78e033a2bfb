#include "server/deadline_server.h"

#include <fcntl.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <utility>

#include "server/deadline_stream.h"
#include "server/tls_session.h"

namespace handeye::server {

namespace {

using std::chrono::microseconds;
using Clock = std::chrono::steady_clock;

// Runs every task at once on the thread that enqueues it: cpp-httplib's listening loop, whose
// only task per accepted socket (process_and_close_socket) admits and parks it without waiting.
class InlineTaskQueue final : public httplib::TaskQueue {
 public:
  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override {}
};

// At most one warning every 10 s about refused connections, with their count: a client that
// opens thousands must not flood the log.
void WarnRefused(const std::string& client, int cap) {
  static std::atomic<std::int64_t> last_ms{0};
  static std::atomic<int> refused{0};
  ++refused;
  const std::int64_t now_ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now().time_since_epoch())
          .count();
  std::int64_t last = last_ms.load();
  if (now_ms - last < 10000 || !last_ms.compare_exchange_strong(last, now_ms)) return;
  spdlog::warn(
      "{} connection(s) refused with 503, the latest from {}: more than {} open from "
      "one address (--max-connections-per-client)",
      refused.exchange(0), client, cap);
}

}  // namespace

DeadlineServer::DeadlineServer(RequestDeadlines deadlines, ConnectionLimits limits,
                               std::unique_ptr<TlsContext> tls)
    : deadlines_(deadlines), limits_(limits), tls_(std::move(tls)) {
  new_task_queue = [] { return new InlineTaskQueue; };
}

DeadlineServer::~DeadlineServer() { Drain(); }

int DeadlineServer::Bind(const std::string& host, int port) {
  const int bound = port == 0 ? bind_to_any_port(host) : (bind_to_port(host, port) ? port : -1);
  if (bound < 0) return -1;
  // cpp-httplib listens with a backlog of 5 (CPPHTTPLIB_LISTEN_BACKLOG, compiled into the
  // library): a burst of connections would be refused or retried for seconds. Listening again
  // sets the backlog of a listening socket (Linux).
  if (::listen(svr_sock_, kListenBacklog) != 0) return -1;
  workers_ = std::make_unique<httplib::ThreadPool>(static_cast<std::size_t>(limits_.workers));
  idle_ = std::make_unique<IdleConnections>(
      std::chrono::seconds(keep_alive_timeout_sec_), limits_.max_connections_per_client,
      [this](Connection connection) {
        workers_->enqueue([this, connection]() mutable { Serve(std::move(connection)); });
      });
  return bound;
}

void DeadlineServer::Drain() {
  if (idle_) idle_->Stop();  // no more hand-overs to the workers
  if (workers_) {
    workers_->shutdown();  // the requests being served finish (each with Connection: close)
    workers_.reset();
  }
  idle_.reset();
}

bool DeadlineServer::process_and_close_socket(socket_t sock) {
  std::string client;
  int port = 0;
  EndpointOf(sock, getpeername, client, port);
  if (!idle_ || Stopping()) {
    close(sock);
    return false;
  }
  // Non-blocking: every wait is a poll with a deadline (DeadlineStream), TLS steps included.
  fcntl(sock, F_SETFL, fcntl(sock, F_GETFL) | O_NONBLOCK);
  if (!idle_->Admit(client)) {
    RefuseTooManyConnections(sock, client);
    return false;
  }
  Connection connection{sock, client, keep_alive_max_count_, nullptr};
  if (tls_) {
    connection.tls = tls_->NewSession(sock);
    if (!connection.tls) {
      idle_->Close(connection);
      return false;
    }
  }
  idle_->Park(std::move(connection));
  return true;
}

void DeadlineServer::RefuseTooManyConnections(socket_t sock, const std::string& client) {
  WarnRefused(client, limits_.max_connections_per_client);
  if (tls_) {  // no handshake for a refused client: it gets the close
    close(sock);
    return;
  }
  const std::string response = RawProblemResponse(
      Problem::kTooManyConnections, "Service Unavailable",
      "this address already holds " + std::to_string(limits_.max_connections_per_client) +
          " open connections (--max-connections-per-client): close idle ones, or reuse them");
  // A fresh socket's buffer takes the few hundred bytes at once.
  if (send(sock, response.data(), response.size(), MSG_NOSIGNAL | MSG_DONTWAIT) < 0) {
    close(sock);
    return;
  }
  shutdown(sock, SHUT_WR);
  idle_->Discard(sock);
}

namespace {

// A client that sends its next request at once (a script, a controller streaming pairs) finds
// this worker still there: parking and waking a connection costs two epoll calls and two thread
// hand-overs per request, which held GET of a calibration to 55 % of a bare server's rate. A
// connection that stays quiet this long is parked as before, so an idle one holds a worker
// for at most this long.
constexpr int kLingerForNextRequestMs = 1;

bool NextRequestArrivesSoon(int sock) {
  pollfd ready{sock, POLLIN, 0};
  return poll(&ready, 1, kLingerForNextRequestMs) > 0;
}

}  // namespace

void DeadlineServer::Serve(Connection connection) {
  const DeadlineStream::Timeouts timeouts{
      deadlines_, std::chrono::seconds(read_timeout_sec_) + microseconds(read_timeout_usec_),
      std::chrono::seconds(write_timeout_sec_) + microseconds(write_timeout_usec_)};
  DeadlineStream stream(connection, timeouts, [this] { return Stopping(); });
  if (connection.tls && !connection.tls->handshake_done()) {
    stream.BeginRequest();
    if (!stream.Handshake()) return idle_->Close(connection);
    if (!stream.HasBufferedInput()) return idle_->Park(std::move(connection));
  }
  // As detail::process_server_socket_core, one request at a time while its bytes are here: up
  // to keep_alive_max_count_ per connection; the last one, and any begun while stopping, is
  // answered with Connection: close.
  while (connection.requests_left > 0 && !Stopping()) {
    const bool last = connection.requests_left == 1;
    --connection.requests_left;
    stream.BeginRequest();
    bool connection_closed = false;
    const bool ok = process_request(stream, last || Stopping(), connection_closed, nullptr);
    if (!ok || connection_closed || last) break;
    if (!stream.HasBufferedInput() && !NextRequestArrivesSoon(connection.sock)) {
      return idle_->Park(std::move(connection));
    }
  }
  idle_->Close(connection);
}

}  // namespace handeye::server
