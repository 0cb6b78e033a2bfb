// A raw TCP client for daemon tests that misbehave on purpose: bytes sent one at a time, idle
// connections, half-closes, several source addresses; and a parser of the responses it reads.
#pragma once

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "daemon_fixture.h"

namespace handeye::testing {

using Clock = std::chrono::steady_clock;

inline const std::string kHealthzRequest = "GET /healthz HTTP/1.1\r\nHost: localhost\r\n\r\n";

inline double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What a raw client saw of the daemon.
struct Exchange {
  std::string received;
  bool closed = false;            // the daemon closed (or reset) the connection
  double seconds_to_answer = -1;  // from the start to the daemon's first byte; -1: none came
  double seconds_to_close = -1;   // from the start to the close; -1: still open
  std::size_t bytes_sent = 0;
};

// The complete responses at the start of `text` (bodies delimited by Content-Length).
inline std::vector<HttpReply> ParseResponses(const std::string& text) {
  std::vector<HttpReply> replies;
  std::size_t at = 0;
  for (;;) {
    const std::size_t header_end = text.find("\r\n\r\n", at);
    if (header_end == std::string::npos) break;
    HttpReply reply;
    std::istringstream head(text.substr(at, header_end - at));
    std::string line;
    std::string version;
    std::getline(head, line);
    std::istringstream(line) >> version >> reply.status;
    while (std::getline(head, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const std::size_t colon = line.find(':');
      if (colon == std::string::npos) continue;
      const std::size_t value_start = line.find_first_not_of(' ', colon + 1);
      reply.headers.emplace(line.substr(0, colon),
                            value_start == std::string::npos ? "" : line.substr(value_start));
    }
    const std::string length_header = reply.Header("Content-Length");
    const std::size_t length = length_header.empty() ? 0 : std::stoul(length_header);
    const std::size_t body_start = header_end + 4;
    if (text.size() < body_start + length) break;
    reply.body = text.substr(body_start, length);
    reply.doc = json::parse(reply.body, nullptr, false);
    replies.push_back(reply);
    at = body_start + length;
  }
  return replies;
}

// A TCP connection to the daemon on 127.0.0.1, for clients that misbehave on purpose.
class RawClient {
 public:
  // `source`: the local address to connect from (any of 127.0.0.0/8 is this machine), so that
  // a test can play clients at several addresses; nullptr: the kernel's choice.
  explicit RawClient(int port, const char* source = nullptr)
      : fd_(socket(AF_INET, SOCK_STREAM, 0)) {
    if (fd_ >= 0 && source != nullptr) {
      sockaddr_in local{};
      local.sin_family = AF_INET;
      inet_pton(AF_INET, source, &local.sin_addr);
      if (bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0) {
        close(fd_);
        fd_ = -1;
      }
    }
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    if (fd_ >= 0 && !ConnectWithin(reinterpret_cast<sockaddr*>(&addr), sizeof addr, 2000)) {
      close(fd_);
      fd_ = -1;
    }
    int yes = 1;  // one byte per segment, at once
    if (fd_ >= 0) setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  }
  ~RawClient() {
    if (fd_ >= 0) close(fd_);
  }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;

  bool connected() const { return fd_ >= 0; }

  // connect() that gives up after `timeout_ms` (a full listen backlog makes it retry for
  // minutes); the socket is blocking again afterwards.
  bool ConnectWithin(const sockaddr* addr, socklen_t length, int timeout_ms) {
    const int flags = fcntl(fd_, F_GETFL);
    fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
    bool connected = connect(fd_, addr, length) == 0;
    if (!connected && errno == EINPROGRESS) {
      pollfd ready{fd_, POLLOUT, 0};
      int error = 0;
      socklen_t error_length = sizeof error;
      connected = poll(&ready, 1, timeout_ms) == 1 &&
                  getsockopt(fd_, SOL_SOCKET, SO_ERROR, &error, &error_length) == 0 && error == 0;
    }
    fcntl(fd_, F_SETFL, flags);
    return connected;
  }

  int fd() const { return fd_; }

  // Waits up to `timeout` for bytes (or the close) from the daemon: true when they came.
  bool WaitReadable(std::chrono::milliseconds timeout) const {
    pollfd ready{fd_, POLLIN, 0};
    return poll(&ready, 1, static_cast<int>(timeout.count())) == 1;
  }

  // True while the daemon keeps the connection open and has sent nothing (polls without waiting).
  bool OpenAndSilent() const {
    pollfd ready{fd_, POLLIN, 0};
    return fd_ >= 0 && poll(&ready, 1, 0) == 0;
  }

  // Ends the client's side (the daemon reads end of file) while it still reads the answer.
  void ShutdownWrite() { shutdown(fd_, SHUT_WR); }

  bool Send(const std::string& bytes) {
    return send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) ==
           static_cast<ssize_t>(bytes.size());
  }

  // Sends `bytes` one at a time, `gap` apart, reading all the while, until the daemon closes
  // the connection, `responses` complete responses have arrived, or `timeout` has passed.
  Exchange Trickle(const std::string& bytes, std::chrono::milliseconds gap,
                   std::chrono::milliseconds timeout, std::size_t responses = SIZE_MAX) {
    Exchange exchange;
    const auto start = Clock::now();
    const auto give_up = start + timeout;
    auto next_send = start;
    while (!exchange.closed && Clock::now() < give_up &&
           (responses == SIZE_MAX || ParseResponses(exchange.received).size() < responses)) {
      if (exchange.bytes_sent < bytes.size() && Clock::now() >= next_send) {
        if (send(fd_, &bytes[exchange.bytes_sent], 1, MSG_NOSIGNAL) == 1) ++exchange.bytes_sent;
        next_send += gap;
      }
      ReceiveOnce(exchange.bytes_sent < bytes.size() ? std::min(next_send, give_up) : give_up,
                  start, &exchange);
    }
    return exchange;
  }

  // Reads until the daemon closes the connection or `timeout` passes.
  Exchange ReadUntilClosed(std::chrono::milliseconds timeout) {
    return Trickle("", std::chrono::milliseconds(0), timeout);
  }

  // Reads until `count` complete responses have arrived (or a close, or `timeout`).
  std::vector<HttpReply> ReadResponses(std::size_t count, std::chrono::milliseconds timeout) {
    return ParseResponses(Trickle("", std::chrono::milliseconds(0), timeout, count).received);
  }

 private:
  // One wait (until `until` at most) for bytes or the close, recorded in `exchange`.
  void ReceiveOnce(Clock::time_point until, Clock::time_point start, Exchange* exchange) {
    const auto wait = std::max<Clock::duration>(until - Clock::now(), Clock::duration::zero());
    pollfd ready{fd_, POLLIN, 0};
    const auto wait_ms = std::chrono::ceil<std::chrono::milliseconds>(wait).count();
    if (poll(&ready, 1, static_cast<int>(wait_ms)) <= 0) return;
    char buffer[4096];
    const ssize_t received = recv(fd_, buffer, sizeof buffer, 0);
    if (received > 0) {
      if (exchange->received.empty()) exchange->seconds_to_answer = SecondsSince(start);
      exchange->received.append(buffer, static_cast<std::size_t>(received));
    } else if (received == 0 || errno != EINTR) {
      exchange->closed = true;
      exchange->seconds_to_close = SecondsSince(start);
    }
  }

  int fd_;
};

// The one response of a slow client cut at a deadline: a 408 problem document, then the close.
inline ::testing::AssertionResult IsRequestTimeout(const Exchange& exchange,
                                                   const std::string& detail_part) {
  const std::vector<HttpReply> replies = ParseResponses(exchange.received);
  if (replies.size() != 1) {
    return ::testing::AssertionFailure()
           << replies.size() << " responses in '" << exchange.received << "'";
  }
  const HttpReply& reply = replies[0];
  if (auto problem = reply.IsProblem(408); !problem) return problem;
  if (reply.doc.value("type", "") != "https://handeye.dev/problems/request-timeout" ||
      reply.doc.value("detail", "").find(detail_part) == std::string::npos) {
    return ::testing::AssertionFailure() << "unexpected problem: " << reply.body;
  }
  if (reply.Header("Connection") != "close") {
    return ::testing::AssertionFailure() << "Connection: '" << reply.Header("Connection") << "'";
  }
  if (!exchange.closed) return ::testing::AssertionFailure() << "the connection stayed open";
  return ::testing::AssertionSuccess();
}

}  // namespace handeye::testing
