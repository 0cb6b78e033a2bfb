#include "server/idle_connections.h"

#include <sys/epoll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <vector>

#include "server/tls_session.h"

namespace handeye::server {

namespace {

// How often the watcher looks at the clock (idle timeouts) and at Stop().
constexpr std::chrono::milliseconds kStep{100};
// How long a refused connection is kept for its client to read the answer.
constexpr std::chrono::seconds kDiscardLinger{1};

}  // namespace

IdleConnections::IdleConnections(Clock::duration idle_timeout, int max_per_client, Ready ready)
    : idle_timeout_(idle_timeout),
      max_per_client_(max_per_client),
      ready_(std::move(ready)),
      epoll_fd_(epoll_create1(EPOLL_CLOEXEC)),
      thread_([this] { Loop(); }) {}

IdleConnections::~IdleConnections() {
  Stop();
  if (epoll_fd_ >= 0) close(epoll_fd_);
}

bool IdleConnections::Admit(const std::string& client) {
  std::lock_guard lock(mutex_);
  int& count = per_client_[client];
  if (count >= max_per_client_) {
    if (count == 0) per_client_.erase(client);
    return false;
  }
  ++count;
  ++open_;
  return true;
}

void IdleConnections::Uncount(const std::string& client) {
  std::lock_guard lock(mutex_);
  const auto it = per_client_.find(client);
  if (it == per_client_.end()) return;
  if (--it->second <= 0) per_client_.erase(it);
  --open_;
}

void IdleConnections::Close(const Connection& connection) {
  if (connection.tls) connection.tls->CloseNotify();
  shutdown(connection.sock, SHUT_RDWR);
  close(connection.sock);
  Uncount(connection.client);
}

void IdleConnections::Park(Connection connection) {
  Watch({std::move(connection), Clock::now() + idle_timeout_, false});
}

void IdleConnections::Discard(int sock) {
  Watch({Connection{sock, "", 0, nullptr}, Clock::now() + kDiscardLinger, true});
}

void IdleConnections::Watch(Watched watched) {
  std::unique_lock lock(mutex_);
  const int sock = watched.connection.sock;
  epoll_event event{};
  event.events = EPOLLIN | EPOLLRDHUP | EPOLLONESHOT;
  event.data.fd = sock;
  if (stopped_ || epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, sock, &event) != 0) {
    lock.unlock();
    if (watched.discard) {
      close(sock);
    } else {
      Close(watched.connection);
    }
    return;
  }
  watched_[sock] = std::move(watched);
}

void IdleConnections::Stop() {
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
}

void IdleConnections::CloseExpired(Clock::time_point now) {
  std::vector<Watched> expired;
  {
    std::lock_guard lock(mutex_);
    for (auto it = watched_.begin(); it != watched_.end();) {
      if (!stopped_ && it->second.deadline > now) {
        ++it;
        continue;
      }
      epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, it->first, nullptr);
      expired.push_back(std::move(it->second));
      it = watched_.erase(it);
    }
  }
  for (const Watched& watched : expired) {
    if (watched.discard) {
      close(watched.connection.sock);
    } else {
      Close(watched.connection);
    }
  }
}

void IdleConnections::Loop() {
  std::array<epoll_event, 256> events{};
  auto last_scan = Clock::now();
  while (!stopping_) {
    const int count = epoll_wait(epoll_fd_, events.data(), static_cast<int>(events.size()),
                                 static_cast<int>(kStep.count()));
    if (count < 0 && errno != EINTR) break;
    for (int k = 0; k < count; ++k) {
      const int sock = events[static_cast<std::size_t>(k)].data.fd;
      Watched watched;
      {
        std::lock_guard lock(mutex_);
        const auto it = watched_.find(sock);
        if (it == watched_.end()) continue;
        epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, sock, nullptr);
        watched = std::move(it->second);
        watched_.erase(it);
      }
      if (!watched.discard) {
        ready_(std::move(watched.connection));
        continue;
      }
      std::array<char, 4096> sink{};
      const ssize_t received = recv(sock, sink.data(), sink.size(), MSG_DONTWAIT);
      if (received > 0 || (received < 0 && (errno == EAGAIN || errno == EINTR))) {
        Watch(std::move(watched));  // more to drop; the deadline stays
      } else {
        close(sock);  // the client closed: it has read the answer
      }
    }
    if (const auto now = Clock::now(); now - last_scan >= kStep) {
      CloseExpired(now);
      last_scan = now;
    }
  }
  {
    std::lock_guard lock(mutex_);
    stopped_ = true;
  }
  CloseExpired(Clock::now());  // every watched connection, now stopped_ is set
}

}  // namespace handeye::server
