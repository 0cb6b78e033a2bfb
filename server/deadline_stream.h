// The httplib::Stream under DeadlineServer (server/deadline_server.h): one connection's socket,
// plain or TLS, with the request deadlines measured from each request's first byte. Reads are
// buffered like cpp-httplib's SocketStream (its line reader asks for one byte at a time); bytes
// left in the buffer after a request (a pipelined one) are served before the connection is
// parked. Not thread-safe: one worker thread owns it while it serves the connection.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "server/deadline_server.h"
#include "server/httplib_include.h"
#include "server/idle_connections.h"
#include "server/problems.h"

namespace handeye::server {

class DeadlineStream final : public httplib::Stream {
 public:
  using Clock = std::chrono::steady_clock;
  struct Timeouts {
    RequestDeadlines deadlines;
    std::chrono::microseconds read;   // per wait for the client's next bytes (set_read_timeout)
    std::chrono::microseconds write;  // per wait for the socket to take bytes (set_write_timeout)
  };

  // `connection`'s socket is non-blocking; `stopping` says when to give up waiting.
  DeadlineStream(const Connection& connection, Timeouts timeouts, std::function<bool()> stopping);

  // Starts the deadlines of a request (or a TLS handshake) whose first byte has arrived.
  void BeginRequest();
  // TLS: completes the handshake within the header deadline; false when it fails or times out.
  bool Handshake();
  // Bytes of the next request are here already (in the buffer, or decrypted by TLS).
  bool HasBufferedInput() const;

  bool is_readable() const override;
  bool is_writable() const override;
  ssize_t read(char* ptr, size_t size) override;
  using httplib::Stream::write;
  ssize_t write(const char* ptr, size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  socket_t socket() const override { return sock_; }

 private:
  size_t Buffered() const { return buffer_end_ - buffer_begin_; }
  bool HeaderDeadlineApplies() const;
  Clock::time_point Deadline() const;
  void NoteHeaderBytes(const char* data, size_t size);
  ssize_t Receive();
  ssize_t AnswerRequestTimeout();
  bool SendAll(const char* data, size_t size);
  // One read or write on the socket or the TLS session: the byte count, 0 at the end of the
  // stream, -1 on an error, or kWouldBlock with *wait set to the poll events to wait for.
  ssize_t ReadSome(char* data, size_t size, short* wait);
  ssize_t WriteSome(const char* data, size_t size, short* wait);

  const socket_t sock_;
  TlsSession* const tls_;  // owned by the connection; nullptr for plain HTTP
  const Timeouts timeouts_;
  const std::function<bool()> stopping_;
  std::array<char, 4096> buffer_{};
  size_t buffer_begin_ = 0;
  size_t buffer_end_ = 0;
  Clock::time_point request_start_ = Clock::now();
  bool header_complete_ = false;
  std::uint32_t last_four_bytes_ = 0;  // the latest header bytes, to find CR LF CR LF
  bool failed_ = false;                // after a 408: every read and write fails
};

// The numeric address and port of the peer (getpeername) or of the local end (getsockname).
void EndpointOf(socket_t sock, int (*get_name)(int, sockaddr*, socklen_t*), std::string& ip,
                int& port);

// A complete problem+json response with Connection: close, as raw bytes, for the answers the
// connection layer writes itself (408, 503): cpp-httplib never sees those requests. `reason` is
// the status line's reason phrase ("Request Timeout").
std::string RawProblemResponse(Problem problem, const char* reason, const std::string& detail);

}  // namespace handeye::server
