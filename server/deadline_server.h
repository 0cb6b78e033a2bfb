// handeyed's HTTP(S) server: cpp-httplib's request handling (routing, keep-alive, 413, chunked
// bodies, 100-continue) over a connection layer of its own, so that neither idle nor slow
// clients can hold the HTTP workers.
//
// Idle clients: a connection waits for each request's first byte in IdleConnections (one epoll
// thread), not on a worker; a worker takes it only once bytes are there, serves that request
// (and any pipelined behind it) and parks it again. The listen backlog is kListenBacklog (cpp-
// httplib's is 5), and one client address may hold at most max_connections_per_client open
// connections: beyond, it is answered 503 problem+json and the connection closed.
//
// Slow clients: the socket stream under cpp-httplib (DeadlineStream) measures two deadlines from
// the first byte of each request:
//   - header_timeout: the request line and headers (up to the blank line) must be complete;
//   - request_timeout: the whole request, body included.
// When one passes, the stream answers `408 Request Timeout` (problem+json, Connection: close),
// logs a warning naming the peer, and fails every further read and write, so that cpp-httplib
// abandons the connection and the worker is free again. Responses are not bounded by these
// deadlines (a slow handler is not a slow client); the write timeout still applies to them.
//
// TLS (with a certificate): the same, over OpenSSL sessions driven in non-blocking steps
// (server/tls_session.h); the handshake must complete within header_timeout of its first byte.
//
// Stopping: stop() closes the listening socket; Drain() then closes every idle connection and
// waits for the requests being served, which give up within a poll step (100 ms) of silence.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "server/httplib_include.h"
#include "server/idle_connections.h"

namespace handeye::server {

class TlsContext;

inline constexpr int kListenBacklog = 1024;

struct RequestDeadlines {
  std::chrono::seconds header_timeout{10};   // first byte to the end of the header block
  std::chrono::seconds request_timeout{60};  // first byte to the last byte of the body
};

struct ConnectionLimits {
  int workers = 64;                       // threads serving requests
  int max_connections_per_client = 4096;  // open connections per client address
};

// True on an HTTP worker whose current request was cut by a deadline (answered 408 by the
// stream): cpp-httplib itself only saw a failed read and reports its own 400 to the logger.
bool CurrentRequestTimedOut();

class DeadlineServer : public httplib::Server {
 public:
  // `tls`: serve HTTPS with it; nullptr: plain HTTP.
  DeadlineServer(RequestDeadlines deadlines, ConnectionLimits limits,
                 std::unique_ptr<TlsContext> tls);
  ~DeadlineServer() override;

  // Binds `host`:`port` (0: any free port) and listens with kListenBacklog; call after the
  // timeouts are set. Returns the port, or -1.
  int Bind(const std::string& host, int port);
  // After listen_after_bind() has returned (stop()): closes the idle connections and waits for
  // the requests in progress. Idempotent.
  void Drain();

 private:
  // cpp-httplib's per-connection entry point (a private virtual of httplib::Server), run here on
  // the listening thread itself (InlineTaskQueue): admits the connection and parks it, or
  // answers 503 when its client holds too many.
  bool process_and_close_socket(socket_t sock) override;
  // On a worker: the requests whose bytes have arrived on `connection`, then parks it again
  // (or closes it).
  void Serve(Connection connection);
  void RefuseTooManyConnections(socket_t sock, const std::string& client);

  // Server::stop() closes the listening socket first; is_running() only turns false after
  // listen_after_bind() has returned, so it cannot tell a worker to finish.
  bool Stopping() const { return svr_sock_ == INVALID_SOCKET; }

  const RequestDeadlines deadlines_;
  const ConnectionLimits limits_;
  const std::unique_ptr<TlsContext> tls_;
  std::unique_ptr<IdleConnections> idle_;
  std::unique_ptr<httplib::ThreadPool> workers_;
};

}  // namespace handeye::server
