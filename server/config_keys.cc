#include "server/config_keys.h"

#include <algorithm>
#include <stdexcept>
#include <type_traits>

namespace handeye {

namespace {

using nlohmann::json;

enum class Check { kNone, kPositive, kNonNegative };

CLI::Option* Checked(CLI::Option* option, Check check) {
  if (check == Check::kPositive) option->check(CLI::PositiveNumber);
  if (check == Check::kNonNegative) option->check(CLI::NonNegativeNumber);
  return option;
}

// A setting held in one field of ServerConfig: flag, environment and file all set it.
template <typename T>
ConfigKey Field(std::string file_key, std::string flag, std::string env, T ServerConfig::*field,
                std::string help, Check check = Check::kNone,
                const std::vector<std::string>& choices = {}) {
  ConfigKey key{std::move(file_key), std::move(flag), std::move(env), std::move(help), {}, {}};
  key.add = [field, check, choices](CLI::App& app, ServerConfig& config, const ConfigKey& k) {
    CLI::Option* option = Checked(app.add_option(k.flag, config.*field, k.help), check);
    if (!k.env.empty()) option->envname(k.env);
    if (!choices.empty()) option->check(CLI::IsMember(choices));
    return option->capture_default_str();
  };
  key.from_file = [field, choices](const json& value, ServerConfig& config) {
    T parsed = value.get<T>();
    if constexpr (std::is_same_v<T, std::string>) {
      if (!choices.empty() && std::find(choices.begin(), choices.end(), parsed) == choices.end()) {
        throw std::runtime_error("must be one of " + CLI::detail::join(choices, ", ") + ", got '" +
                                 parsed + "'");
      }
    }
    config.*field = std::move(parsed);
  };
  return key;
}

Role ParseRole(const std::string& name) {
  if (name == "read") return Role::kRead;
  if (name == "write") return Role::kWrite;
  if (name == "admin") return Role::kAdmin;
  throw std::runtime_error("role must be read, write or admin, got '" + name + "'");
}

std::vector<ConfigKey> MakeTable(std::string* listen) {
  std::vector<ConfigKey> keys;
  keys.push_back(
      {"listen", "--listen", "HANDEYE_LISTEN", "HOST:PORT to listen on",
       [listen](CLI::App& app, ServerConfig&, const ConfigKey& k) {
         return app.add_option(k.flag, *listen, k.help)->envname(k.env)->capture_default_str();
       },
       [listen](const json& value, ServerConfig&) { *listen = value.get<std::string>(); }});
  keys.push_back(Field("db", "--db", "HANDEYE_DB", &ServerConfig::db_path,
                       "SQLite database file (created on first start), or a PostgreSQL URI "
                       "postgresql://user@host:port/dbname for several daemons on one database"));
  keys.push_back(Field("log_format", "--log-format", "HANDEYE_LOG_FORMAT",
                       &ServerConfig::log_format, "text or json (one JSON object per line)",
                       Check::kNone, {"text", "json"}));
  keys.push_back(Field("log_level", "--log-level", "HANDEYE_LOG_LEVEL", &ServerConfig::log_level,
                       "trace, debug, info, warn, error", Check::kNone,
                       {"trace", "debug", "info", "warn", "error"}));
  keys.push_back(Field("threads", "--threads", "HANDEYE_THREADS", &ServerConfig::threads,
                       "HTTP worker threads", Check::kPositive));
  keys.push_back(Field(
      "solver_threads", "--solver-threads", "HANDEYE_SOLVER_THREADS", &ServerConfig::solver_threads,
      "Background solve workers (0: one per core of the machine)", Check::kNonNegative));
  keys.push_back(Field("solve_settle_ms", "--solve-settle-ms", "HANDEYE_SOLVE_SETTLE_MS",
                       &ServerConfig::solve_settle_ms,
                       "Auto-solve: milliseconds without new poses before a session is solved",
                       Check::kNonNegative));
  keys.push_back(Field("solve_max_delay_ms", "--solve-max-delay-ms", "HANDEYE_SOLVE_MAX_DELAY_MS",
                       &ServerConfig::solve_max_delay_ms,
                       "Auto-solve: longest wait in milliseconds while poses keep arriving",
                       Check::kNonNegative));
  keys.push_back(Field("max_pairs_per_session", "--max-pairs-per-session",
                       "HANDEYE_MAX_PAIRS_PER_SESSION", &ServerConfig::max_pairs_per_session,
                       "Pose pairs a session may hold (409 session-full beyond)",
                       Check::kPositive));
  keys.push_back(Field("max_stream_samples", "--max-stream-samples", "HANDEYE_MAX_STREAM_SAMPLES",
                       &ServerConfig::max_stream_samples,
                       "Samples each stream of a stream session may hold (409 session-full "
                       "beyond)",
                       Check::kPositive));
  keys.push_back(Field("body_limit_bytes", "--body-limit", "HANDEYE_BODY_LIMIT",
                       &ServerConfig::body_limit_bytes,
                       "Largest request body in bytes (413 beyond)"));
  keys.push_back(Field("pose_tolerance", "--pose-tolerance", "HANDEYE_POSE_TOLERANCE",
                       &ServerConfig::pose_tolerance,
                       "Largest max |RᵀR - I| of a matrix and | |q| - 1 | of a quaternion "
                       "accepted (projected onto the nearest rotation and reported; 422 beyond)",
                       Check::kNonNegative));
  keys.push_back(Field("read_timeout_s", "--read-timeout", "HANDEYE_READ_TIMEOUT",
                       &ServerConfig::read_timeout_s, "Seconds to wait for a request"));
  keys.push_back(Field("header_timeout_s", "--header-timeout", "HANDEYE_HEADER_TIMEOUT",
                       &ServerConfig::header_timeout_s,
                       "Seconds from a request's first byte until its headers must be complete "
                       "(408 beyond; over HTTPS too)",
                       Check::kPositive));
  keys.push_back(Field("request_timeout_s", "--request-timeout", "HANDEYE_REQUEST_TIMEOUT",
                       &ServerConfig::request_timeout_s,
                       "Seconds from a request's first byte until all of it, body included, must "
                       "have arrived (408 beyond; over HTTPS too)",
                       Check::kPositive));
  keys.push_back(Field("write_timeout_s", "--write-timeout", "HANDEYE_WRITE_TIMEOUT",
                       &ServerConfig::write_timeout_s, "Seconds to write a response"));
  keys.push_back(Field("keep_alive_max", "--keep-alive-max", "HANDEYE_KEEP_ALIVE_MAX",
                       &ServerConfig::keep_alive_max, "Requests per keep-alive connection",
                       Check::kPositive));
  keys.push_back(
      Field("max_connections_per_client", "--max-connections-per-client",
            "HANDEYE_MAX_CONNECTIONS_PER_CLIENT", &ServerConfig::max_connections_per_client,
            "Open connections one client address may hold (503 beyond)", Check::kPositive));
  ConfigKey hosts{"allowed_hosts",
                  "--allowed-hosts",
                  "HANDEYE_ALLOWED_HOSTS",
                  "Host header names served, comma-separated (421 for others; * for any). "
                  "Default: localhost, 127.0.0.1, ::1, the listen address, the host name",
                  {},
                  {}};
  hosts.add = [](CLI::App& app, ServerConfig& config, const ConfigKey& k) {
    return app.add_option(k.flag, config.allowed_hosts, k.help)->envname(k.env)->delimiter(',');
  };
  hosts.from_file = [](const json& value, ServerConfig& config) {
    config.allowed_hosts = value.get<std::vector<std::string>>();
  };
  keys.push_back(std::move(hosts));
  keys.push_back(Field("solve_claim_lease_s", "--solve-claim-lease", "HANDEYE_SOLVE_CLAIM_LEASE",
                       &ServerConfig::solve_claim_lease_s,
                       "PostgreSQL: seconds a daemon's claim on a background solve holds before "
                       "another daemon may take it over (the claim of a daemon that was killed)",
                       Check::kPositive));
  keys.push_back(Field("catch_up_interval_s", "--catch-up-interval", "HANDEYE_CATCH_UP_INTERVAL",
                       &ServerConfig::catch_up_interval_s,
                       "PostgreSQL: seconds between two looks for sessions left unsolved (by a "
                       "daemon that was killed); SQLite looks once, at start",
                       Check::kPositive));
  keys.push_back(Field("durability", "--durability", "HANDEYE_DURABILITY",
                       &ServerConfig::durability,
                       "full: every acknowledged pose survives a power cut; normal: survives a "
                       "crash of the daemon, not of the machine (faster)",
                       Check::kNone, {"full", "normal"}));
  keys.push_back(Field("keep_solve_documents", "--keep-solve-documents",
                       "HANDEYE_KEEP_SOLVE_DOCUMENTS", &ServerConfig::keep_solve_documents,
                       "Full calibration documents kept per session; older solves keep only "
                       "their summary (0: keep all)",
                       Check::kNonNegative));
  keys.push_back(Field("integrity_check", "--integrity-check", "HANDEYE_INTEGRITY_CHECK",
                       &ServerConfig::integrity_check,
                       "SQLite's full check of the database (PRAGMA quick_check): background "
                       "(after the daemon listens; /readyz 503 if it fails), startup (before it "
                       "listens) or off",
                       Check::kNone, {"background", "startup", "off"}));
  ConfigKey insecure{"insecure",
                     "--insecure",
                     "HANDEYE_INSECURE",
                     "Allow listening on a non-loopback address without API tokens",
                     {},
                     {}};
  insecure.add = [](CLI::App& app, ServerConfig& config, const ConfigKey& k) {
    return app.add_flag(k.flag, config.insecure, k.help)->envname(k.env);
  };
  insecure.from_file = [](const json& value, ServerConfig& config) {
    config.insecure = value.get<bool>();
  };
  keys.push_back(std::move(insecure));
  keys.push_back(Field("tls_cert", "--tls-cert", "HANDEYE_TLS_CERT", &ServerConfig::tls_cert,
                       "PEM certificate: serve HTTPS"));
  keys.push_back(Field("tls_key", "--tls-key", "HANDEYE_TLS_KEY", &ServerConfig::tls_key,
                       "PEM private key for --tls-cert"));
  // Tokens are secrets: in the file only, never on a command line or in the environment.
  ConfigKey tokens{"tokens", "", "", "[{token, role: read|write|admin, name}]", {}, {}};
  tokens.from_file = [](const json& value, ServerConfig& config) {
    config.tokens.clear();
    for (const json& t : value) {
      const std::string token = t.at("token").get<std::string>();
      // An empty token would match an empty "Authorization: Bearer " header.
      if (token.empty()) throw std::runtime_error("a token must not be empty");
      config.tokens.push_back({token, ParseRole(t.value("role", "read")), t.value("name", "")});
    }
  };
  keys.push_back(std::move(tokens));
  return keys;
}

}  // namespace

std::vector<ConfigKey> ConfigKeys(std::string* listen) { return MakeTable(listen); }

std::string ConfigFileKeyList() {
  std::string listen;
  std::string list;
  for (const ConfigKey& key : ConfigKeys(&listen)) {
    if (!list.empty()) list += ", ";
    list += key.file_key;
    if (key.file_key == "tokens") list += ": " + key.help;
  }
  return list;
}

}  // namespace handeye
