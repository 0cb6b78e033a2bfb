// handeyed: the hand-eye calibration daemon (README "Configuration").
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string_view>
#include <thread>

#include "api/json_text.h"
#include "server/config.h"
#include "server/daemon.h"
#include "server/deadline_server.h"
#include "server/httplib_include.h"
#include "server/tls_session.h"
#include "storage/open_store.h"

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

// `%*` in the text pattern: the message with control characters and backslashes escaped (\n,
// \r, \t, \\, \xNN) and invalid UTF-8 as \xNN, so that a client's bytes in a path or a name
// can never start a line of their own (a forged log entry).
class EscapedTextMessage : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&,
              spdlog::memory_buf_t& dest) override {
    std::string text;
    text.reserve(msg.payload.size());
    for (const char c : std::string_view(msg.payload.data(), msg.payload.size())) {
      const auto byte = static_cast<unsigned char>(c);
      if (c == '\\') {
        text += "\\\\";
      } else if (c == '\n') {
        text += "\\n";
      } else if (c == '\r') {
        text += "\\r";
      } else if (c == '\t') {
        text += "\\t";
      } else if (byte < 0x20 || byte == 0x7F) {
        std::array<char, 5> escaped{};
        std::snprintf(escaped.data(), escaped.size(), "\\x%02X", byte);
        text += escaped.data();
      } else {
        text += c;
      }
    }
    const std::string safe = handeye::EscapeInvalidUtf8(text);
    dest.append(safe.data(), safe.data() + safe.size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<EscapedTextMessage>();
  }
};

void SetUpLogging(const ServerConfig& config) {
  auto logger = spdlog::stderr_logger_mt("handeyed");
  auto formatter = std::make_unique<spdlog::pattern_formatter>(spdlog::pattern_time_type::utc);
  if (config.log_format == "json") {
    formatter->add_flag<JsonStringMessage>('*').set_pattern(
        R"({"time":"%Y-%m-%dT%H:%M:%S.%eZ","level":"%l","logger":"%n","message":%*})");
  } else {
    formatter->add_flag<EscapedTextMessage>('*').set_pattern("%Y-%m-%dT%H:%M:%S.%eZ %l %*");
  }
  logger->set_formatter(std::move(formatter));
  logger->set_level(spdlog::level::from_str(config.log_level));
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
}

// Plain HTTP and HTTPS alike bound the time a client may take to send a request, and hold idle
// connections off the workers (DeadlineServer). nullptr when the TLS files do not load.
std::unique_ptr<handeye::server::DeadlineServer> MakeServer(const ServerConfig& config) {
  std::unique_ptr<handeye::server::TlsContext> tls;
  if (!config.tls_cert.empty()) {
    auto loaded = handeye::server::TlsContext::Load(config.tls_cert, config.tls_key);
    if (!loaded) {
      spdlog::critical("cannot load TLS certificate {} / key {}: {}", config.tls_cert,
                       config.tls_key, loaded.error().message);
      return nullptr;
    }
    tls = std::move(loaded).value();
  }
  const handeye::server::RequestDeadlines deadlines{std::chrono::seconds(config.header_timeout_s),
                                                    std::chrono::seconds(config.request_timeout_s)};
  const handeye::server::ConnectionLimits limits{config.threads, config.max_connections_per_client};
  return std::make_unique<handeye::server::DeadlineServer>(deadlines, limits, std::move(tls));
}

// Idle connections cost a file descriptor each, not a thread: take every descriptor the hard
// limit allows (the soft limit is often 1,024).
void RaiseOpenFileLimit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0 || limit.rlim_cur >= limit.rlim_max) return;
  limit.rlim_cur = limit.rlim_max;
  if (setrlimit(RLIMIT_NOFILE, &limit) != 0) {
    spdlog::warn("cannot raise the open-file limit: {}", std::strerror(errno));
  }
}

void Configure(httplib::Server& server, const ServerConfig& config) {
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
  RaiseOpenFileLimit();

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
  store_options.max_pairs_per_session = config->max_pairs_per_session;
  store_options.max_samples_per_stream = config->max_stream_samples;
  store_options.quick_check = config->integrity_check == "startup";
  const bool postgres = handeye::storage::IsPostgresUri(config->db_path);
  const std::filesystem::path db_dir = std::filesystem::path(config->db_path).parent_path();
  if (!postgres && !db_dir.empty()) {
    std::error_code ignored;
    std::filesystem::create_directories(db_dir, ignored);
  }
  const std::string db_name = handeye::storage::DisplayDbName(config->db_path);
  auto store = handeye::storage::OpenStore(config->db_path, store_options);
  if (!store) {
    spdlog::critical("cannot open database {}: {}", db_name, store.status().ToString());
    return 1;
  }
  handeye::server::DaemonContext context(*config, std::move(*store));
  context.StartCatchUpAfterRestart();
  if (config->integrity_check == "background") context.StartIntegrityCheck();

  std::unique_ptr<handeye::server::DeadlineServer> server = MakeServer(*config);
  if (!server) return 1;
  Configure(*server, *config);
  handeye::server::RegisterRoutes(*server, context);

  std::thread signal_thread([&] {
    int signal_number = 0;
    sigwait(&stop_signals, &signal_number);
    spdlog::info("signal {}: stopping (finishing in-flight requests and solves)", signal_number);
    server->stop();
  });

  const int port = server->Bind(config->host, config->port);
  if (port < 0) {
    spdlog::critical("cannot listen on {}:{}", config->host, config->port);
    kill(getpid(), SIGTERM);  // the signal thread's sigwait takes it (all threads block it)
    signal_thread.join();
    return 1;
  }
  spdlog::info("handeyed listening on {}://{}:{} (database {})",
               config->tls_cert.empty() ? "http" : "https", config->host, port, db_name);
  server->listen_after_bind();

  signal_thread.join();
  server->Drain();
  context.scheduler.Stop();
  spdlog::info("stopped");
  return 0;
}
