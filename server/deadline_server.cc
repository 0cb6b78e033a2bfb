#include "server/deadline_server.h"

#include <netdb.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>

#include "server/http_util.h"

namespace handeye::server {

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::microseconds;
using std::chrono::milliseconds;

thread_local bool current_request_timed_out = false;

// The longest a wait for client bytes runs before it looks at Stopping() again.
constexpr milliseconds kPollStep{100};

// poll() on one socket for `events`, for up to `timeout` (rounded up to milliseconds):
// > 0 ready, 0 timed out, < 0 error.
int PollSocket(socket_t sock, short events, Clock::duration timeout) {
  pollfd fd{sock, events, 0};
  const auto timeout_ms =
      std::chrono::ceil<milliseconds>(std::max(timeout, Clock::duration::zero()));
  const int wait_ms = static_cast<int>(std::min<std::int64_t>(timeout_ms.count(), INT_MAX));
  for (;;) {
    const int ready = poll(&fd, 1, wait_ms);
    if (ready >= 0 || errno != EINTR) return ready;
  }
}

// cpp-httplib's detail::is_socket_alive: false once the client has closed the connection (a
// response would go nowhere); bytes waiting to be read mean it is alive.
bool PeerConnected(socket_t sock) {
  if (PollSocket(sock, POLLIN, Clock::duration::zero()) == 0) return true;
  char byte = 0;
  return recv(sock, &byte, 1, MSG_PEEK) > 0;
}

// Numeric address and port of one end of `sock` (`get_name` is getpeername or getsockname).
void EndpointOf(socket_t sock, int (*get_name)(int, sockaddr*, socklen_t*), std::string& ip,
                int& port) {
  sockaddr_storage addr{};
  socklen_t length = sizeof addr;
  if (get_name(sock, reinterpret_cast<sockaddr*>(&addr), &length) != 0) return;
  std::array<char, NI_MAXHOST> host{};
  std::array<char, NI_MAXSERV> service{};
  if (getnameinfo(reinterpret_cast<const sockaddr*>(&addr), length, host.data(),
                  static_cast<socklen_t>(host.size()), service.data(),
                  static_cast<socklen_t>(service.size()), NI_NUMERICHOST | NI_NUMERICSERV) != 0) {
    return;
  }
  ip = host.data();
  port = std::atoi(service.data());
}

// An httplib::Stream over one accepted socket that enforces RequestDeadlines (see the header).
// Reads are buffered like cpp-httplib's SocketStream (its line reader asks for one byte at a
// time); the buffer lives as long as the connection, so pipelined requests are kept.
// Not thread-safe: one worker thread owns it.
class DeadlineStream final : public httplib::Stream {
 public:
  struct Timeouts {
    RequestDeadlines deadlines;
    microseconds read;   // per wait for the client's next bytes (set_read_timeout)
    microseconds write;  // per wait for the socket to take bytes (set_write_timeout)
  };

  DeadlineStream(socket_t sock, Timeouts timeouts, std::function<bool()> stopping)
      : sock_(sock), timeouts_(timeouts), stopping_(std::move(stopping)) {}

  // Waits up to `idle` for the first byte of the next request: false on timeout, stop or error.
  bool WaitForRequest(std::chrono::seconds idle) {
    if (Buffered() > 0) return true;  // a pipelined request is here already
    const auto give_up = Clock::now() + idle;
    while (!stopping_()) {
      const auto left = give_up - Clock::now();
      if (left < Clock::duration::zero()) return false;
      const int ready = PollSocket(sock_, POLLIN, std::min<Clock::duration>(left, kPollStep));
      if (ready != 0) return ready > 0;
    }
    return false;
  }

  // Starts the deadlines of a request whose first byte has arrived.
  void BeginRequest() {
    current_request_timed_out = false;
    request_start_ = Clock::now();
    header_complete_ = false;
    last_four_bytes_ = 0;
  }

  bool is_readable() const override {
    if (failed_) return false;
    if (Buffered() > 0) return true;
    const auto wait = std::min<Clock::duration>(timeouts_.read, Deadline() - Clock::now());
    return PollSocket(sock_, POLLIN, wait) > 0;
  }

  bool is_writable() const override {
    return !failed_ && PollSocket(sock_, POLLOUT, timeouts_.write) > 0 && PeerConnected(sock_);
  }

  ssize_t read(char* ptr, size_t size) override {
    if (failed_) return -1;
    if (Buffered() == 0) {
      const ssize_t received = Receive();
      if (received <= 0) return received;
    }
    const size_t count = std::min(size, Buffered());
    std::memcpy(ptr, buffer_.data() + buffer_begin_, count);
    buffer_begin_ += count;
    if (!header_complete_) NoteHeaderBytes(ptr, count);
    return static_cast<ssize_t>(count);
  }

  using httplib::Stream::write;
  ssize_t write(const char* ptr, size_t size) override {
    if (failed_ || !PeerConnected(sock_)) return -1;
    return SendAll(ptr, size) ? static_cast<ssize_t>(size) : -1;
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    EndpointOf(sock_, getpeername, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    EndpointOf(sock_, getsockname, ip, port);
  }
  socket_t socket() const override { return sock_; }

 private:
  size_t Buffered() const { return buffer_end_ - buffer_begin_; }

  // Until the header block is complete, the earlier of the two deadlines applies.
  bool HeaderDeadlineApplies() const {
    return !header_complete_ &&
           timeouts_.deadlines.header_timeout <= timeouts_.deadlines.request_timeout;
  }
  Clock::time_point Deadline() const {
    return request_start_ + (HeaderDeadlineApplies() ? timeouts_.deadlines.header_timeout
                                                     : timeouts_.deadlines.request_timeout);
  }

  // The header block ends at the first empty line, CR LF CR LF (cpp-httplib skips lines that end
  // in a bare LF, so those never end it).
  void NoteHeaderBytes(const char* data, size_t size) {
    for (size_t k = 0; k < size && !header_complete_; ++k) {
      last_four_bytes_ = (last_four_bytes_ << 8) | static_cast<unsigned char>(data[k]);
      header_complete_ = last_four_bytes_ == 0x0D0A0D0Au;
    }
  }

  // Fills the empty buffer with the client's next bytes: their count; 0 when the client closed;
  // -1 on an error, after a whole read timeout of silence (as cpp-httplib), on a stop, or when
  // the deadline passed (after answering 408).
  ssize_t Receive() {
    const auto read_deadline = Clock::now() + timeouts_.read;
    for (;;) {
      const auto now = Clock::now();
      const auto deadline = Deadline();
      if (now >= deadline) return AnswerRequestTimeout();
      if (now >= read_deadline) return -1;
      const int ready =
          PollSocket(sock_, POLLIN,
                     std::min({read_deadline - now, deadline - now, Clock::duration(kPollStep)}));
      if (ready < 0) return -1;
      if (ready == 0) {
        if (stopping_()) return -1;  // a stop does not wait for a silent client
        continue;
      }
      ssize_t received = 0;
      do {
        received = recv(sock_, buffer_.data(), buffer_.size(), 0);
      } while (received < 0 && errno == EINTR);
      if (received > 0) {
        buffer_begin_ = 0;
        buffer_end_ = static_cast<size_t>(received);
      }
      return received;
    }
  }

  // Writes the whole 408 response itself (cpp-httplib only sees failing reads), then fails the
  // stream. Returns -1 for read() to pass on.
  ssize_t AnswerRequestTimeout() {
    const std::string detail =
        HeaderDeadlineApplies()
            ? "the request headers did not arrive within " +
                  std::to_string(timeouts_.deadlines.header_timeout.count()) + " s"
            : "the request did not arrive completely within " +
                  std::to_string(timeouts_.deadlines.request_timeout.count()) + " s";
    httplib::Response problem;
    WriteProblem(problem, 408, "request-timeout", "Request timeout", detail);
    const std::string response = std::string("HTTP/1.1 408 Request Timeout\r\n") +
                                 "Content-Type: " + kProblemJson + "\r\n" +
                                 "Content-Length: " + std::to_string(problem.body.size()) + "\r\n" +
                                 "Connection: close\r\n\r\n" + problem.body;
    // Logged first: once the client has the 408 it may close, and the socket has no peer then.
    std::string ip;
    int port = 0;
    get_remote_ip_and_port(ip, port);
    spdlog::warn("slow client {}:{}: {}; answering 408 and closing the connection", ip, port,
                 detail);
    SendAll(response.data(), response.size());
    current_request_timed_out = true;
    shutdown(sock_, SHUT_WR);  // the client sees the end of the response at once
    failed_ = true;
    return -1;
  }

  // Sends all of `data`, waiting up to the write timeout each time the socket takes no more.
  bool SendAll(const char* data, size_t size) {
    while (size > 0) {
      if (PollSocket(sock_, POLLOUT, timeouts_.write) <= 0) return false;
      const ssize_t sent = send(sock_, data, size, MSG_NOSIGNAL);
      if (sent < 0 && errno == EINTR) continue;
      if (sent <= 0) return false;
      data += sent;
      size -= static_cast<size_t>(sent);
    }
    return true;
  }

  const socket_t sock_;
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

}  // namespace

bool CurrentRequestTimedOut() { return current_request_timed_out; }

bool DeadlineServer::process_and_close_socket(socket_t sock) {
  const DeadlineStream::Timeouts timeouts{
      deadlines_, std::chrono::seconds(read_timeout_sec_) + microseconds(read_timeout_usec_),
      std::chrono::seconds(write_timeout_sec_) + microseconds(write_timeout_usec_)};
  DeadlineStream stream(sock, timeouts, [this] { return Stopping(); });
  // As detail::process_server_socket_core: up to keep_alive_max_count_ requests, each after a
  // wait of at most keep_alive_timeout_sec_ for its first byte; the last one, and any begun
  // while stopping, is answered with Connection: close.
  bool ok = false;
  for (std::size_t left = keep_alive_max_count_; left > 0; --left) {
    if (Stopping() || !stream.WaitForRequest(std::chrono::seconds(keep_alive_timeout_sec_))) break;
    stream.BeginRequest();
    bool connection_closed = false;
    ok = process_request(stream, left == 1 || Stopping(), connection_closed, nullptr);
    if (!ok || connection_closed) break;
  }
  shutdown(sock, SHUT_RDWR);
  close(sock);
  return ok;
}

}  // namespace handeye::server
