#include "server/deadline_stream.h"

#include <netdb.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/types.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>

#include "server/http_util.h"
#include "server/tls_session.h"

namespace handeye::server {

namespace {

using Clock = DeadlineStream::Clock;
using std::chrono::milliseconds;

thread_local bool current_request_timed_out = false;

// The longest a wait for client bytes runs before it looks at `stopping` again.
constexpr milliseconds kPollStep{100};
// ReadSome / WriteSome: nothing could be done now; poll for *wait and try again.
constexpr ssize_t kWouldBlock = -2;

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

// A TLS step as ReadSome / WriteSome report it.
ssize_t FromTls(const TlsStep& step, short* wait) {
  switch (step.wait) {
    case TlsWait::kNone:
      return step.bytes;
    case TlsWait::kRead:
      *wait = POLLIN;
      return kWouldBlock;
    case TlsWait::kWrite:
      *wait = POLLOUT;
      return kWouldBlock;
    case TlsWait::kFailed:
      break;
  }
  return -1;
}

}  // namespace

bool CurrentRequestTimedOut() { return current_request_timed_out; }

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

std::string RawProblemResponse(Problem problem, const char* reason, const std::string& detail) {
  httplib::Response response;
  WriteProblem(response, problem, detail);
  return "HTTP/1.1 " + std::to_string(response.status) + " " + reason + "\r\n" +
         "Content-Type: " + kProblemJson + "\r\n" +
         "Content-Length: " + std::to_string(response.body.size()) + "\r\n" +
         "Connection: close\r\n\r\n" + response.body;
}

DeadlineStream::DeadlineStream(const Connection& connection, Timeouts timeouts,
                               std::function<bool()> stopping)
    : sock_(connection.sock),
      tls_(connection.tls.get()),
      timeouts_(timeouts),
      stopping_(std::move(stopping)) {}

void DeadlineStream::BeginRequest() {
  current_request_timed_out = false;
  request_start_ = Clock::now();
  header_complete_ = false;
  last_four_bytes_ = 0;
}

bool DeadlineStream::Handshake() {
  const auto give_up = request_start_ + timeouts_.deadlines.header_timeout;
  for (;;) {
    short wait = POLLIN;
    const ssize_t done = FromTls(tls_->Accept(), &wait);
    if (done != kWouldBlock) return done > 0;
    const auto left = give_up - Clock::now();
    if (left <= Clock::duration::zero() || stopping_()) {
      std::string ip;
      int port = 0;
      get_remote_ip_and_port(ip, port);
      spdlog::warn("slow client {}:{}: no TLS handshake within {} s; closing the connection", ip,
                   port, timeouts_.deadlines.header_timeout.count());
      return false;
    }
    if (PollSocket(sock_, wait, std::min<Clock::duration>(left, kPollStep)) < 0) return false;
  }
}

bool DeadlineStream::HasBufferedInput() const {
  return Buffered() > 0 || (tls_ != nullptr && tls_->Pending());
}

bool DeadlineStream::is_readable() const {
  if (failed_) return false;
  if (HasBufferedInput()) return true;
  const auto wait = std::min<Clock::duration>(timeouts_.read, Deadline() - Clock::now());
  return PollSocket(sock_, POLLIN, wait) > 0;
}

// No check that the client still reads (cpp-httplib's is_socket_alive): a client that
// half-closed its side (shutdown SHUT_WR) after the request still waits for the response, and a
// send to a client that is gone fails by itself.
bool DeadlineStream::is_writable() const {
  return !failed_ && PollSocket(sock_, POLLOUT, timeouts_.write) > 0;
}

ssize_t DeadlineStream::read(char* ptr, size_t size) {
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

ssize_t DeadlineStream::write(const char* ptr, size_t size) {
  if (failed_) return -1;
  return SendAll(ptr, size) ? static_cast<ssize_t>(size) : -1;
}

void DeadlineStream::get_remote_ip_and_port(std::string& ip, int& port) const {
  EndpointOf(sock_, getpeername, ip, port);
}

void DeadlineStream::get_local_ip_and_port(std::string& ip, int& port) const {
  EndpointOf(sock_, getsockname, ip, port);
}

// Until the header block is complete, the earlier of the two deadlines applies.
bool DeadlineStream::HeaderDeadlineApplies() const {
  return !header_complete_ &&
         timeouts_.deadlines.header_timeout <= timeouts_.deadlines.request_timeout;
}

Clock::time_point DeadlineStream::Deadline() const {
  return request_start_ + (HeaderDeadlineApplies() ? timeouts_.deadlines.header_timeout
                                                   : timeouts_.deadlines.request_timeout);
}

// The header block ends at the first empty line, CR LF CR LF (cpp-httplib skips lines that end
// in a bare LF, so those never end it).
void DeadlineStream::NoteHeaderBytes(const char* data, size_t size) {
  for (size_t k = 0; k < size && !header_complete_; ++k) {
    last_four_bytes_ = (last_four_bytes_ << 8) | static_cast<unsigned char>(data[k]);
    header_complete_ = last_four_bytes_ == 0x0D0A0D0Au;
  }
}

ssize_t DeadlineStream::ReadSome(char* data, size_t size, short* wait) {
  if (tls_ != nullptr) return FromTls(tls_->Read(data, size), wait);
  const ssize_t received = recv(sock_, data, size, 0);
  if (received >= 0) return received;
  *wait = POLLIN;
  return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR ? kWouldBlock : -1;
}

ssize_t DeadlineStream::WriteSome(const char* data, size_t size, short* wait) {
  if (tls_ != nullptr) return FromTls(tls_->Write(data, size), wait);
  const ssize_t sent = send(sock_, data, size, MSG_NOSIGNAL);
  if (sent > 0) return sent;
  *wait = POLLOUT;
  return sent < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? kWouldBlock : -1;
}

// Fills the empty buffer with the client's next bytes: their count; 0 when the client closed;
// -1 on an error, after a whole read timeout of silence (as cpp-httplib), on a stop, or when
// the deadline passed (after answering 408).
ssize_t DeadlineStream::Receive() {
  const auto read_deadline = Clock::now() + timeouts_.read;
  short wait = POLLIN;
  bool try_first = tls_ != nullptr && tls_->Pending();  // decrypted bytes need no poll
  for (;;) {
    const auto now = Clock::now();
    const auto deadline = Deadline();
    if (now >= deadline) return AnswerRequestTimeout();
    if (now >= read_deadline) return -1;
    if (!try_first) {
      const int ready = PollSocket(
          sock_, wait, std::min({read_deadline - now, deadline - now, Clock::duration(kPollStep)}));
      if (ready < 0) return -1;
      if (ready == 0) {
        if (stopping_()) return -1;  // a stop does not wait for a silent client
        continue;
      }
    }
    try_first = false;
    const ssize_t received = ReadSome(buffer_.data(), buffer_.size(), &wait);
    if (received == kWouldBlock) continue;
    if (received > 0) {
      buffer_begin_ = 0;
      buffer_end_ = static_cast<size_t>(received);
    }
    return received;
  }
}

// Writes the whole 408 response itself (cpp-httplib only sees failing reads), then fails the
// stream. Returns -1 for read() to pass on.
ssize_t DeadlineStream::AnswerRequestTimeout() {
  const std::string detail =
      HeaderDeadlineApplies()
          ? "the request headers did not arrive within " +
                std::to_string(timeouts_.deadlines.header_timeout.count()) + " s"
          : "the request did not arrive completely within " +
                std::to_string(timeouts_.deadlines.request_timeout.count()) + " s";
  const std::string response =
      RawProblemResponse(Problem::kRequestTimeout, "Request Timeout", detail);
  // Logged first: once the client has the 408 it may close, and the socket has no peer then.
  std::string ip;
  int port = 0;
  get_remote_ip_and_port(ip, port);
  spdlog::warn("slow client {}:{}: {}; answering 408 and closing the connection", ip, port, detail);
  SendAll(response.data(), response.size());
  current_request_timed_out = true;
  if (tls_ != nullptr) tls_->CloseNotify();
  shutdown(sock_, SHUT_WR);  // the client sees the end of the response at once
  failed_ = true;
  return -1;
}

// Sends all of `data`, waiting up to the write timeout each time the socket takes no more.
bool DeadlineStream::SendAll(const char* data, size_t size) {
  short wait = POLLOUT;
  while (size > 0) {
    if (PollSocket(sock_, wait, timeouts_.write) <= 0) return false;
    const ssize_t sent = WriteSome(data, size, &wait);
    if (sent == kWouldBlock) continue;
    if (sent <= 0) return false;
    data += sent;
    size -= static_cast<size_t>(sent);
    wait = POLLOUT;
  }
  return true;
}

}  // namespace handeye::server
