// libFuzzer target: any bytes as an HTTP request to the real router (all routes, auth, problem
// documents) of an in-process daemon on a loopback port, over a real TCP connection. The text
// "{SID}" in an input is replaced by the id of a session created at start, so the fuzzer reaches
// the per-session routes. The daemon must answer every request with a status line and never a
// 500, and must keep answering.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>

#include "server/daemon.h"
#include "server/httplib_include.h"

namespace {

struct Fixture {
  std::unique_ptr<handeye::server::DaemonContext> context;
  httplib::Server server;
  int port = 0;
  std::string session_id;
  std::thread thread;

  Fixture() {
    // Warnings and errors only: an access-log line per input slowed the fuzzing, and buried
    // what the daemon said before a failure.
    spdlog::set_level(spdlog::level::warn);
    const std::string db = std::filesystem::temp_directory_path() /
                           ("handeye-router-fuzz-" + std::to_string(getpid()) + ".db");
    handeye::storage::StoreOptions options;
    options.durability = handeye::storage::Durability::kNormal;
    auto store = handeye::storage::OpenSqliteStore(db, options);
    if (!store) std::abort();
    handeye::ServerConfig config;
    config.tokens = {{"fuzz-admin", handeye::Role::kAdmin, "fuzz"}};
    context = std::make_unique<handeye::server::DaemonContext>(config, std::move(*store));
    handeye::storage::SessionSpec spec;
    spec.name = "fuzz";
    session_id = context->store->CreateSession(spec)->id;
    server.set_payload_max_length(1 << 16);
    server.set_read_timeout(1, 0);
    handeye::server::RegisterRoutes(server, *context);
    port = server.bind_to_any_port("127.0.0.1");
    thread = std::thread([this] { server.listen_after_bind(); });
    while (!server.is_running()) std::this_thread::yield();
  }
};

Fixture& TheFixture() {
  static Fixture* fixture = new Fixture();  // lives for the whole fuzzing run
  return *fixture;
}

// A connected socket to the daemon. libFuzzer's -timeout alarm (SIGALRM, every few seconds) can
// interrupt connect(), as it once did in CI: the attempt is then made again on a new socket.
int Connect(int port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  for (;;) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    if (fd >= 0 && connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0) {
      return fd;
    }
    const int error = errno;
    if (fd >= 0) close(fd);
    if (fd >= 0 && error == EINTR) continue;
    std::fprintf(stderr, "router_fuzzer: cannot connect to the daemon: %s\n", std::strerror(error));
    std::abort();
  }
}

std::string Exchange(int port, const std::string& request) {
  const int fd = Connect(port);
  std::size_t sent = 0;
  while (sent < request.size()) {
    const ssize_t n = send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  shutdown(fd, SHUT_WR);
  std::string response;
  char buffer[4096];
  for (;;) {
    const ssize_t n = recv(fd, buffer, sizeof buffer, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    response.append(buffer, static_cast<std::size_t>(n));
  }
  close(fd);
  return response;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Fixture& f = TheFixture();
  std::string request(reinterpret_cast<const char*>(data), size);
  for (std::size_t at; (at = request.find("{SID}")) != std::string::npos;) {
    request.replace(at, 5, f.session_id);
  }
  const std::string response = Exchange(f.port, request);
  // cpp-httplib may close a connection on a request line it cannot read at all; anything it
  // answers must be a well-formed status line, and never a 500.
  if (!response.empty() &&
      (response.rfind("HTTP/1.1 ", 0) != 0 || response.compare(9, 3, "500") == 0)) {
    // The reproducer holds the request; what the daemon answered is said here.
    std::fprintf(stderr, "router_fuzzer: the daemon answered\n%s\n", response.c_str());
    __builtin_trap();
  }
  return 0;
}
