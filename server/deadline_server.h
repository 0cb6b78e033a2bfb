// A plain-HTTP server whose requests must arrive in bounded time, so that slow clients
// (slowloris: a request sent one byte a second) cannot hold an HTTP worker thread forever.
//
// cpp-httplib's read timeout bounds each recv() on its own; a client that sends a byte just
// before every timeout keeps its worker indefinitely. DeadlineServer keeps the whole of
// cpp-httplib's request handling (routing, keep-alive, 413, chunked bodies, 100-continue) and
// replaces only the socket stream under it by one that also measures two deadlines from the
// first byte of each request:
//   - header_timeout: the request line and headers (up to the blank line) must be complete;
//   - request_timeout: the whole request, body included.
// When one passes, the stream answers `408 Request Timeout` (problem+json, Connection: close),
// logs a warning naming the peer, and fails every further read and write, so that cpp-httplib
// abandons the connection and the worker is free again. Responses are not bounded by these
// deadlines (a slow handler is not a slow client); the write timeout still applies to them.
//
// Stopping: a worker waiting for a client's next bytes gives up within a poll step (100 ms of
// silence) once stop() was called, so slow or idle connections never delay a graceful stop.
//
// TLS: httplib::SSLServer overrides the same hook with its own SSL stream, so these deadlines
// apply to plain HTTP only; with --tls-cert the daemon keeps SSLServer and its per-recv timeout.
#pragma once

#include <chrono>

#include "server/httplib_include.h"

namespace handeye::server {

struct RequestDeadlines {
  std::chrono::seconds header_timeout{10};   // first byte to the end of the header block
  std::chrono::seconds request_timeout{60};  // first byte to the last byte of the body
};

// True on an HTTP worker whose current request was cut by a deadline (answered 408 by the
// stream): cpp-httplib itself only saw a failed read and reports its own 400 to the logger.
bool CurrentRequestTimedOut();

class DeadlineServer : public httplib::Server {
 public:
  explicit DeadlineServer(RequestDeadlines deadlines) : deadlines_(deadlines) {}

 private:
  // cpp-httplib's per-connection entry point (a private virtual of httplib::Server, called on a
  // worker thread for every accepted socket): the keep-alive loop of
  // detail::process_server_socket_core, over a DeadlineStream. Closes `sock`.
  bool process_and_close_socket(socket_t sock) override;

  // Server::stop() closes the listening socket first; is_running() only turns false after every
  // worker has finished, so it cannot tell a worker to finish.
  bool Stopping() const { return svr_sock_ == INVALID_SOCKET; }

  RequestDeadlines deadlines_;
};

}  // namespace handeye::server
