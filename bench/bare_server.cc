// bare_http_server: the reference for bench/http_bench.sh. A cpp-httplib server with nothing
// behind it: every GET and POST is answered 200 with the same small JSON body. It is configured
// like handeyed's Configure() in server/main.cc (thread pool, keep-alive, timeouts, TCP_NODELAY on
// the listening socket), so the ratios measure the daemon's own work and not a difference in
// cpp-httplib settings.
//
//   bare_http_server [PORT] [THREADS]      (defaults: 8081, 8 = handeyed's default --threads)
#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

// About the size of the brief session document a POST /poses answers with.
constexpr const char* kBody =
    R"({"accepted":1,"duplicates":0,"indices":[0],"session":{"id":"bench","pose_count":1,)"
    R"("state":"collecting","state_reason":"","revision":1}})";

httplib::Server* running = nullptr;

void Stop(int) {
  if (running) running->stop();
}

}  // namespace

int main(int argc, char** argv) {
  const int port = argc > 1 ? std::atoi(argv[1]) : 8081;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 8;
  if (port <= 0 || port > 65535 || threads < 1) {
    std::fprintf(stderr, "usage: %s [PORT] [THREADS]\n", argv[0]);
    return 2;
  }

  httplib::Server server;
  server.new_task_queue = [threads] {
    return new httplib::ThreadPool(static_cast<size_t>(threads));
  };
  server.set_payload_max_length(8u << 20);
  server.set_read_timeout(10, 0);
  server.set_write_timeout(10, 0);
  server.set_keep_alive_max_count(1000);
  server.set_keep_alive_timeout(5);
  server.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  });

  auto answer = [](const httplib::Request&, httplib::Response& res) {
    res.set_content(kBody, "application/json");
  };
  server.Get(R"(/.*)", answer);
  server.Post(R"(/.*)", answer);

  running = &server;
  std::signal(SIGTERM, Stop);
  std::signal(SIGINT, Stop);
  std::signal(SIGPIPE, SIG_IGN);
  if (!server.bind_to_port("127.0.0.1", port)) {
    std::fprintf(stderr, "bare_http_server: cannot listen on 127.0.0.1:%d\n", port);
    return 1;
  }
  std::fprintf(stderr, "bare_http_server listening on 127.0.0.1:%d (%d threads)\n", port, threads);
  server.listen_after_bind();
  return 0;
}
