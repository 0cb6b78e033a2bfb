#include "server/config.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netdb.h>
#include <netinet/in.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <thread>

#include "server/config_keys.h"

namespace handeye {

namespace {

using nlohmann::json;

struct ListenAddress {
  std::string host;
  int port = 0;
};

// "HOST:PORT" (IPv6 as "[::1]:8080") into host and port; an empty host is every interface.
Result<ListenAddress> ParseListen(const std::string& listen) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos || colon + 1 == listen.size()) {
    return Error::InvalidInput("listen", "expected HOST:PORT, got '" + listen + "'");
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
    return Error::InvalidInput("listen", "bad port in '" + listen + "'");
  }
  return ListenAddress{host.empty() ? "0.0.0.0" : host, port};
}

// Applies a JSON config file through the key table; throws std::runtime_error naming the key on
// a bad value.
void ApplyConfigFile(const std::string& path, ServerConfig* config, std::string* listen) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot open config file '" + path + "'");
  json doc;
  try {
    doc = json::parse(file);
  } catch (const json::exception& e) {
    throw std::runtime_error("config file '" + path + "': " + e.what());
  }
  if (!doc.is_object()) throw std::runtime_error("config file '" + path + "': expected an object");
  const std::vector<ConfigKey> keys = ConfigKeys(listen);
  for (const auto& [key_name, value] : doc.items()) {
    const std::string name = key_name;  // Clang 14 cannot capture a structured binding
    const auto key = std::find_if(keys.begin(), keys.end(),
                                  [&](const ConfigKey& k) { return k.file_key == name; });
    try {
      if (key == keys.end()) throw std::runtime_error("unknown key");
      key->from_file(value, *config);
    } catch (const json::exception& e) {
      throw std::runtime_error("config file '" + path + "': " + name + ": " + e.what());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("config file '" + path + "': " + name + ": " + e.what());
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

int SolverWorkers(const ServerConfig& config) {
  if (config.solver_threads > 0) return config.solver_threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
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

Result<ServerConfig> ValidateServerConfig(ServerConfig config) {
  const auto unusable = [](std::string why) { return Error::InvalidInput("", std::move(why)); };
  if (!IsLoopbackHost(config.host) && config.tokens.empty() && !config.insecure) {
    return unusable(
        "refusing to listen on " + config.host +
        " without API tokens: configure \"tokens\" in the config file, or pass --insecure");
  }
  if (config.tls_cert.empty() != config.tls_key.empty()) {
    return unusable("--tls-cert and --tls-key must be given together");
  }
  if (config.durability != "full" && config.durability != "normal") {
    return unusable("durability must be full or normal, got '" + config.durability + "'");
  }
  if (config.log_format != "text" && config.log_format != "json") {
    return unusable("log-format must be text or json, got '" + config.log_format + "'");
  }
  if (config.threads < 1) return unusable("threads must be at least 1");
  if (config.solver_threads < 0) {
    return unusable("solver_threads must be at least 0 (0: one per core)");
  }
  if (config.solve_settle_ms < 0 || config.solve_max_delay_ms < 0) {
    return unusable("solve delays must not be negative");
  }
  if (config.max_pairs_per_session < 1) return unusable("max_pairs_per_session must be at least 1");
  if (config.max_stream_samples < 1) return unusable("max_stream_samples must be at least 1");
  if (config.solve_claim_lease_s < 1 || config.catch_up_interval_s < 1) {
    return unusable("solve_claim_lease_s and catch_up_interval_s must be at least 1");
  }
  if (!(config.pose_tolerance >= 0 && config.pose_tolerance < 0.5)) {
    return unusable("pose-tolerance must be from 0 to 0.5");
  }
  if (config.header_timeout_s < 1 || config.request_timeout_s < 1) {
    return unusable("header and request timeouts must be at least 1 s");
  }
  if (config.max_connections_per_client < 1)
    return unusable("max-connections-per-client must be at least 1");
  for (const ApiToken& token : config.tokens) {
    if (token.token.empty()) return unusable("tokens: a token must not be empty");
  }
  return config;
}

std::optional<ServerConfig> LoadServerConfig(int argc, char** argv, std::ostream& out,
                                             std::ostream& err, int* exit_status) {
  ServerConfig config;
  config.config_file = FindConfigFile(argc, argv);
  std::string listen = config.host + ":" + std::to_string(config.port);
  try {
    if (!config.config_file.empty()) ApplyConfigFile(config.config_file, &config, &listen);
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
  app.add_option("--config", config.config_file,
                 "JSON config file (keys: " + ConfigFileKeyList() + ")")
      ->envname("HANDEYE_CONFIG");
  const std::vector<ConfigKey> keys = ConfigKeys(&listen);
  for (const ConfigKey& key : keys) {
    if (!key.flag.empty()) key.add(app, config, key);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    *exit_status = app.exit(e, out, err) == 0 ? 0 : 2;
    return std::nullopt;
  }
  Result<ListenAddress> address = ParseListen(listen);
  if (!address) {
    err << "handeyed: " << address.error().ToString() << "\n";
    *exit_status = 2;
    return std::nullopt;
  }
  config.host = std::move(address->host);
  config.port = address->port;
  Result<ServerConfig> valid = ValidateServerConfig(std::move(config));
  if (!valid) {
    err << "handeyed: " << valid.error().ToString() << "\n";
    *exit_status = 2;
    return std::nullopt;
  }
  *exit_status = 0;
  return std::move(valid).value();
}

}  // namespace handeye
