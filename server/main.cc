// handeyed: the hand-eye calibration daemon (README "Configuration").
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "server/config.h"
#include "server/daemon.h"
#include "server/deadline_server.h"
#include "server/httplib_include.h"

namespace {

using handeye::ServerConfig;

// `%*` in a pattern: the message as a JSON string (quotes, control characters and invalid UTF-8
// escaped), so that a JSON log line stays JSON whatever a client put in a path or a name.
class JsonStringMessage : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&,
              spdlog::memory_buf_t& dest) override {
    const std::string text = nlohmann::json(std::string(msg.payload.data(), msg.payload.size()))
                                 .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    dest.append(text.data(), text.data() + text.size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<JsonStringMessage>();
  }
};

void SetUpLogging(const ServerConfig& config) {
  auto logger = spdlog::stderr_logger_mt("handeyed");
  auto formatter = std::make_unique<spdlog::pattern_formatter>(spdlog::pattern_time_type::utc);
  if (config.log_format == "json") {
    formatter->add_flag<JsonStringMessage>('*').set_pattern(
        R"({"time":"%Y-%m-%dT%H:%M:%S.%eZ","level":"%l","logger":"%n","message":%*})");
  } else {
    formatter->set_pattern("%Y-%m-%dT%H:%M:%S.%eZ %l %v");
  }
  logger->set_formatter(std::move(formatter));
  logger->set_level(spdlog::level::from_str(config.log_level));
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
}

// Plain HTTP bounds the time a client may take to send a request (DeadlineServer); SSLServer
// has its own socket loop, so with TLS only cpp-httplib's per-recv read timeout applies.
std::unique_ptr<httplib::Server> MakeServer(const ServerConfig& config) {
  if (config.tls_cert.empty()) {
    const handeye::server::RequestDeadlines deadlines{
        std::chrono::seconds(config.header_timeout_s),
        std::chrono::seconds(config.request_timeout_s)};
    return std::make_unique<handeye::server::DeadlineServer>(deadlines);
  }
  auto server =
      std::make_unique<httplib::SSLServer>(config.tls_cert.c_str(), config.tls_key.c_str());
  if (!server->is_valid()) return nullptr;
  return server;
}

void Configure(httplib::Server& server, const ServerConfig& config) {
  server.new_task_queue = [threads = config.threads] { return new httplib::ThreadPool(threads); };
  server.set_payload_max_length(config.body_limit_bytes);
  server.set_read_timeout(config.read_timeout_s, 0);
  server.set_write_timeout(config.write_timeout_s, 0);
  server.set_keep_alive_max_count(static_cast<std::size_t>(config.keep_alive_max));
  server.set_keep_alive_timeout(5);
  // Small responses on keep-alive connections must not wait for Nagle's algorithm (accepted
  // sockets inherit TCP_NODELAY from the listening socket on Linux).
  server.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  });
}

}  // namespace

int main(int argc, char** argv) {
  int exit_status = 0;
  const std::optional<ServerConfig> config =
      handeye::LoadServerConfig(argc, argv, std::cout, std::cerr, &exit_status);
  if (!config) return exit_status;
  SetUpLogging(*config);

  // SIGTERM / SIGINT are taken by one thread with sigwait, so no handler runs in a request thread.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  signal(SIGPIPE, SIG_IGN);

  handeye::storage::StoreOptions store_options;
  store_options.durability = config->durability == "normal" ? handeye::storage::Durability::kNormal
                                                            : handeye::storage::Durability::kFull;
  // Reads are short, so 16 connections (each with its page cache) serve many more HTTP workers.
  store_options.reader_connections = std::min(config->threads, 16);
  const std::filesystem::path db_dir = std::filesystem::path(config->db_path).parent_path();
  if (!db_dir.empty()) {
    std::error_code ignored;
    std::filesystem::create_directories(db_dir, ignored);
  }
  auto store = handeye::storage::OpenSqliteStore(config->db_path, store_options);
  if (!store) {
    spdlog::critical("cannot open database {}: {}", config->db_path, store.status().ToString());
    return 1;
  }
  handeye::server::DaemonContext context(*config, std::move(*store));
  context.StartCatchUpAfterRestart();

  std::unique_ptr<httplib::Server> server = MakeServer(*config);
  if (!server) {
    spdlog::critical("cannot load TLS certificate {} / key {}", config->tls_cert, config->tls_key);
    return 1;
  }
  Configure(*server, *config);
  handeye::server::RegisterRoutes(*server, context);

  std::thread signal_thread([&] {
    int signal_number = 0;
    sigwait(&stop_signals, &signal_number);
    spdlog::info("signal {}: stopping (finishing in-flight requests and solves)", signal_number);
    server->stop();
  });

  int port = config->port;
  if (port == 0) {
    port = server->bind_to_any_port(config->host);
  } else if (!server->bind_to_port(config->host, port)) {
    port = -1;
  }
  if (port < 0) {
    spdlog::critical("cannot listen on {}:{}", config->host, config->port);
    pthread_kill(signal_thread.native_handle(), SIGTERM);
    signal_thread.join();
    return 1;
  }
  spdlog::info("handeyed listening on {}://{}:{} (database {})",
               config->tls_cert.empty() ? "http" : "https", config->host, port, config->db_path);
  server->listen_after_bind();

  signal_thread.join();
  context.scheduler.Stop();
  spdlog::info("stopped");
  return 0;
}
