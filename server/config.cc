#include "server/config.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netdb.h>
#include <netinet/in.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <array>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>

namespace handeye {

namespace {

using nlohmann::json;

// "HOST:PORT" (IPv6 as "[::1]:8080") into host and port.
bool ParseListen(const std::string& listen, ServerConfig* config, std::string* error) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos || colon + 1 == listen.size()) {
    *error = "listen: expected HOST:PORT, got '" + listen + "'";
    return false;
  }
  std::string host = listen.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  int port = 0;
  try {
    std::size_t used = 0;
    port = std::stoi(listen.substr(colon + 1), &used);
    if (used != listen.size() - colon - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    port = -1;
  }
  if (port < 0 || port > 65535) {
    *error = "listen: bad port in '" + listen + "'";
    return false;
  }
  config->host = host.empty() ? "0.0.0.0" : host;
  config->port = port;
  return true;
}

Role ParseRole(const std::string& name) {
  if (name == "read") return Role::kRead;
  if (name == "write") return Role::kWrite;
  if (name == "admin") return Role::kAdmin;
  throw std::runtime_error("tokens: role must be read, write or admin, got '" + name + "'");
}

// Applies a JSON config file; throws std::runtime_error naming the key on a bad value.
void ApplyConfigFile(const std::string& path, ServerConfig* config) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot open config file '" + path + "'");
  json doc;
  try {
    doc = json::parse(file);
  } catch (const json::exception& e) {
    throw std::runtime_error("config file '" + path + "': " + e.what());
  }
  if (!doc.is_object()) throw std::runtime_error("config file '" + path + "': expected an object");
  for (const auto& [key, value] : doc.items()) {
    try {
      if (key == "listen") {
        std::string error;
        if (!ParseListen(value.get<std::string>(), config, &error)) throw std::runtime_error(error);
      } else if (key == "db")
        config->db_path = value.get<std::string>();
      else if (key == "log_format")
        config->log_format = value.get<std::string>();
      else if (key == "log_level")
        config->log_level = value.get<std::string>();
      else if (key == "threads")
        config->threads = value.get<int>();
      else if (key == "solver_threads")
        config->solver_threads = value.get<int>();
      else if (key == "solve_settle_ms")
        config->solve_settle_ms = value.get<int>();
      else if (key == "solve_max_delay_ms")
        config->solve_max_delay_ms = value.get<int>();
      else if (key == "max_pairs_per_session")
        config->max_pairs_per_session = value.get<std::int64_t>();
      else if (key == "max_stream_samples")
        config->max_stream_samples = value.get<std::int64_t>();
      else if (key == "body_limit_bytes")
        config->body_limit_bytes = value.get<std::size_t>();
      else if (key == "pose_tolerance")
        config->pose_tolerance = value.get<double>();
      else if (key == "read_timeout_s")
        config->read_timeout_s = value.get<int>();
      else if (key == "header_timeout_s")
        config->header_timeout_s = value.get<int>();
      else if (key == "request_timeout_s")
        config->request_timeout_s = value.get<int>();
      else if (key == "write_timeout_s")
        config->write_timeout_s = value.get<int>();
      else if (key == "keep_alive_max")
        config->keep_alive_max = value.get<int>();
      else if (key == "max_connections_per_client")
        config->max_connections_per_client = value.get<int>();
      else if (key == "allowed_hosts")
        config->allowed_hosts = value.get<std::vector<std::string>>();
      else if (key == "durability")
        config->durability = value.get<std::string>();
      else if (key == "solve_claim_lease_s")
        config->solve_claim_lease_s = value.get<int>();
      else if (key == "catch_up_interval_s")
        config->catch_up_interval_s = value.get<int>();
      else if (key == "insecure")
        config->insecure = value.get<bool>();
      else if (key == "tls_cert")
        config->tls_cert = value.get<std::string>();
      else if (key == "tls_key")
        config->tls_key = value.get<std::string>();
      else if (key == "tokens") {
        config->tokens.clear();
        for (const json& t : value) {
          const std::string token = t.at("token").get<std::string>();
          // An empty token would match an empty "Authorization: Bearer " header.
          if (token.empty()) throw std::runtime_error("a token must not be empty");
          config->tokens.push_back(
              {token, ParseRole(t.value("role", "read")), t.value("name", "")});
        }
      } else {
        throw std::runtime_error("unknown key");
      }
    } catch (const json::exception& e) {
      throw std::runtime_error("config file '" + path + "': " + key + ": " + e.what());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("config file '" + path + "': " + key + ": " + e.what());
    }
  }
}

// The --config value from argv or HANDEYE_CONFIG, read before the full parse so that the file's
// values become the defaults that environment and flags override.
std::string FindConfigFile(int argc, char** argv) {
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--config" && k + 1 < argc) return argv[k + 1];
    if (arg.rfind("--config=", 0) == 0) return arg.substr(9);
  }
  const char* env = std::getenv("HANDEYE_CONFIG");
  return env ? env : "";
}

}  // namespace

bool IsLoopbackHost(const std::string& host) {
  if (host == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, host.c_str(), &v6) != 1) return false;
  if (IN6_IS_ADDR_LOOPBACK(&v6)) return true;
  return IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127;
}

std::vector<std::string> AllowedHostNames(const ServerConfig& config) {
  if (!config.allowed_hosts.empty()) return config.allowed_hosts;
  std::vector<std::string> names = {"localhost", "127.0.0.1", "::1", config.host};
  std::array<char, 256> name{};
  if (gethostname(name.data(), name.size() - 1) == 0 && name[0] != '\0') {
    names.emplace_back(name.data());
  }
  // A wildcard listener is reached at any of the machine's addresses.
  ifaddrs* interfaces = nullptr;
  if ((config.host == "0.0.0.0" || config.host == "::") && getifaddrs(&interfaces) == 0) {
    for (const ifaddrs* it = interfaces; it != nullptr; it = it->ifa_next) {
      if (it->ifa_addr == nullptr) continue;
      const int family = it->ifa_addr->sa_family;
      if (family != AF_INET && family != AF_INET6) continue;
      std::array<char, NI_MAXHOST> address{};
      const socklen_t length = family == AF_INET ? sizeof(sockaddr_in) : sizeof(sockaddr_in6);
      if (getnameinfo(it->ifa_addr, length, address.data(), address.size(), nullptr, 0,
                      NI_NUMERICHOST) == 0) {
        names.emplace_back(address.data());
      }
    }
    freeifaddrs(interfaces);
  }
  return names;
}

std::string ValidateServerConfig(const ServerConfig& config) {
  if (!IsLoopbackHost(config.host) && config.tokens.empty() && !config.insecure) {
    return "refusing to listen on " + config.host +
           " without API tokens: configure \"tokens\" in the config file, or pass --insecure";
  }
  if (config.tls_cert.empty() != config.tls_key.empty()) {
    return "--tls-cert and --tls-key must be given together";
  }
  if (config.durability != "full" && config.durability != "normal") {
    return "durability must be full or normal, got '" + config.durability + "'";
  }
  if (config.log_format != "text" && config.log_format != "json") {
    return "log-format must be text or json, got '" + config.log_format + "'";
  }
  if (config.threads < 1 || config.solver_threads < 1) return "thread counts must be at least 1";
  if (config.solve_settle_ms < 0 || config.solve_max_delay_ms < 0) {
    return "solve delays must not be negative";
  }
  if (config.max_pairs_per_session < 1) return "max_pairs_per_session must be at least 1";
  if (config.max_stream_samples < 1) return "max_stream_samples must be at least 1";
  if (config.solve_claim_lease_s < 1 || config.catch_up_interval_s < 1) {
    return "solve_claim_lease_s and catch_up_interval_s must be at least 1";
  }
  if (!(config.pose_tolerance >= 0 && config.pose_tolerance < 0.5)) {
    return "pose-tolerance must be from 0 to 0.5";
  }
  if (config.header_timeout_s < 1 || config.request_timeout_s < 1) {
    return "header and request timeouts must be at least 1 s";
  }
  if (config.max_connections_per_client < 1) return "max-connections-per-client must be at least 1";
  for (const ApiToken& token : config.tokens) {
    if (token.token.empty()) return "tokens: a token must not be empty";
  }
  return "";
}

std::optional<ServerConfig> LoadServerConfig(int argc, char** argv, std::ostream& out,
                                             std::ostream& err, int* exit_status) {
  ServerConfig config;
  config.config_file = FindConfigFile(argc, argv);
  try {
    if (!config.config_file.empty()) ApplyConfigFile(config.config_file, &config);
  } catch (const std::exception& e) {
    err << "handeyed: " << e.what() << "\n";
    *exit_status = 2;
    return std::nullopt;
  }

  CLI::App app{
      "handeyed: the hand-eye calibration daemon (HTTP API, SQLite sessions, background "
      "solving). Precedence: flags, then HANDEYE_* environment variables, then the JSON "
      "config file, then defaults."};
  app.set_version_flag("--version", std::string("handeyed ") + HANDEYE_VERSION,
                       "Print the version and exit");
  std::string listen = config.host + ":" + std::to_string(config.port);
  app.add_option("--listen", listen, "HOST:PORT to listen on")
      ->envname("HANDEYE_LISTEN")
      ->capture_default_str();
  app.add_option("--db", config.db_path,
                 "SQLite database file (created on first start), or a PostgreSQL URI "
                 "postgresql://user@host:port/dbname for several daemons on one database")
      ->envname("HANDEYE_DB")
      ->capture_default_str();
  app.add_option("--config", config.config_file,
                 "JSON config file (keys: listen, db, "
                 "log_format, log_level, threads, solver_threads, solve_settle_ms, "
                 "solve_max_delay_ms, max_pairs_per_session, max_stream_samples, body_limit_bytes, "
                 "pose_tolerance, "
                 "read_timeout_s, header_timeout_s, request_timeout_s, write_timeout_s, "
                 "keep_alive_max, max_connections_per_client, allowed_hosts, durability, "
                 "solve_claim_lease_s, catch_up_interval_s, "
                 "insecure, tls_cert, "
                 "tls_key, tokens: [{token, role: read|write|admin, name}])")
      ->envname("HANDEYE_CONFIG");
  app.add_option("--log-format", config.log_format, "text or json (one JSON object per line)")
      ->envname("HANDEYE_LOG_FORMAT")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  app.add_option("--log-level", config.log_level, "trace, debug, info, warn, error")
      ->envname("HANDEYE_LOG_LEVEL")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();
  app.add_option("--threads", config.threads, "HTTP worker threads")
      ->envname("HANDEYE_THREADS")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--solver-threads", config.solver_threads, "Background solve workers")
      ->envname("HANDEYE_SOLVER_THREADS")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--solve-settle-ms", config.solve_settle_ms,
                 "Auto-solve: milliseconds without new poses before a session is solved")
      ->envname("HANDEYE_SOLVE_SETTLE_MS")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--solve-max-delay-ms", config.solve_max_delay_ms,
                 "Auto-solve: longest wait in milliseconds while poses keep arriving")
      ->envname("HANDEYE_SOLVE_MAX_DELAY_MS")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--max-pairs-per-session", config.max_pairs_per_session,
                 "Pose pairs a session may hold (409 session-full beyond)")
      ->envname("HANDEYE_MAX_PAIRS_PER_SESSION")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-stream-samples", config.max_stream_samples,
                 "Samples each stream of a stream session may hold (409 session-full beyond)")
      ->envname("HANDEYE_MAX_STREAM_SAMPLES")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--body-limit", config.body_limit_bytes,
                 "Largest request body in bytes (413 beyond)")
      ->envname("HANDEYE_BODY_LIMIT")
      ->capture_default_str();
  app.add_option("--pose-tolerance", config.pose_tolerance,
                 "Largest max |RᵀR - I| of a matrix and | |q| - 1 | of a quaternion accepted "
                 "(projected onto the nearest rotation and reported; 422 beyond)")
      ->envname("HANDEYE_POSE_TOLERANCE")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--read-timeout", config.read_timeout_s, "Seconds to wait for a request")
      ->envname("HANDEYE_READ_TIMEOUT")
      ->capture_default_str();
  app.add_option("--header-timeout", config.header_timeout_s,
                 "Seconds from a request's first byte until its headers must be complete (408 "
                 "beyond; over HTTPS too)")
      ->envname("HANDEYE_HEADER_TIMEOUT")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--request-timeout", config.request_timeout_s,
                 "Seconds from a request's first byte until all of it, body included, must have "
                 "arrived (408 beyond; over HTTPS too)")
      ->envname("HANDEYE_REQUEST_TIMEOUT")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--write-timeout", config.write_timeout_s, "Seconds to write a response")
      ->envname("HANDEYE_WRITE_TIMEOUT")
      ->capture_default_str();
  app.add_option("--max-connections-per-client", config.max_connections_per_client,
                 "Open connections one client address may hold (503 beyond)")
      ->envname("HANDEYE_MAX_CONNECTIONS_PER_CLIENT")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--allowed-hosts", config.allowed_hosts,
                 "Host header names served, comma-separated (421 for others; * for any). "
                 "Default: localhost, 127.0.0.1, ::1, the listen address, the host name")
      ->envname("HANDEYE_ALLOWED_HOSTS")
      ->delimiter(',');
  app.add_option("--solve-claim-lease", config.solve_claim_lease_s,
                 "PostgreSQL: seconds a daemon's claim on a background solve holds before another "
                 "daemon may take it over (the claim of a daemon that was killed)")
      ->envname("HANDEYE_SOLVE_CLAIM_LEASE")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--catch-up-interval", config.catch_up_interval_s,
                 "PostgreSQL: seconds between two looks for sessions left unsolved (by a daemon "
                 "that was killed); SQLite looks once, at start")
      ->envname("HANDEYE_CATCH_UP_INTERVAL")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--durability", config.durability,
                 "full: every acknowledged pose survives a power cut; normal: survives a crash of "
                 "the daemon, not of the machine (faster)")
      ->envname("HANDEYE_DURABILITY")
      ->check(CLI::IsMember({"full", "normal"}))
      ->capture_default_str();
  app.add_flag("--insecure", config.insecure,
               "Allow listening on a non-loopback address without API tokens")
      ->envname("HANDEYE_INSECURE");
  app.add_option("--tls-cert", config.tls_cert, "PEM certificate: serve HTTPS")
      ->envname("HANDEYE_TLS_CERT");
  app.add_option("--tls-key", config.tls_key, "PEM private key for --tls-cert")
      ->envname("HANDEYE_TLS_KEY");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    *exit_status = app.exit(e, out, err) == 0 ? 0 : 2;
    return std::nullopt;
  }
  std::string error;
  if (!ParseListen(listen, &config, &error)) {
    err << "handeyed: " << error << "\n";
    *exit_status = 2;
    return std::nullopt;
  }
  if (const std::string why = ValidateServerConfig(config); !why.empty()) {
    err << "handeyed: " << why << "\n";
    *exit_status = 2;
    return std::nullopt;
  }
  *exit_status = 0;
  return config;
}

}  // namespace handeye
