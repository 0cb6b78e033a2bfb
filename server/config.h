// handeyed's configuration: command-line flags, then HANDEYE_* environment variables, then a JSON
// config file, then defaults (highest precedence first).
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "solver/status.h"

namespace handeye {

enum class Role { kRead = 0, kWrite = 1, kAdmin = 2 };  // each includes the ones before it

struct ApiToken {
  std::string token;
  Role role = Role::kRead;
  std::string name;  // for logs; never the token itself
};

struct ServerConfig {
  std::string host = "127.0.0.1";
  int port = 8080;
  std::string db_path = "./handeye.db";
  std::string log_format = "text";  // text | json
  std::string log_level = "info";   // trace | debug | info | warn | error
  int threads = 64;        // HTTP worker threads (cpp-httplib holds one per keep-alive connection)
  int solver_threads = 0;  // background solve workers; 0: one per core (SolverWorkers)
  int solve_settle_ms = 100;     // an auto-solve waits this long after the latest pose...
  int solve_max_delay_ms = 800;  // ...but no longer than this after the first one waiting
  std::int64_t max_pairs_per_session = 20000;  // 409 session-full beyond
  std::int64_t max_stream_samples = 200000;    // per stream of a stream session (500 Hz, 400 s)
  std::size_t body_limit_bytes = 8u << 20;
  double pose_tolerance = 1e-3;  // max |RᵀR - I|, | |q| - 1 | repaired at intake (422 beyond)
  int read_timeout_s = 10;       // per wait for request bytes (cpp-httplib's read timeout)
  int header_timeout_s = 10;     // request line and headers, from their first byte (408 after)
  int request_timeout_s = 60;    // the whole request, body included (408 after)
  int write_timeout_s = 10;
  int keep_alive_max = 1000;  // requests per keep-alive connection
  // Open connections from one address (503 beyond): above the 2,000 idle ones a single script
  // may open and still leave room for that address's real requests; it bounds one client's file
  // descriptors, not the idle connections themselves, which cost no worker.
  int max_connections_per_client = 4096;
  std::vector<std::string> allowed_hosts;  // Host names served (421 else); empty: the defaults
  std::string durability = "full";         // full | normal (SQLite synchronous)
  // background: open on a read of the schema, the full PRAGMA quick_check after listening;
  // startup: the check before listening (as a restart took seconds per GB); off: none.
  std::string integrity_check = "background";
  // Full calibration documents kept per session; older solves keep their summary (0: all).
  int keep_solve_documents = 20;
  // Several daemons on one PostgreSQL database (issue 17): how long a background solve's claim
  // holds before another daemon may take it over (a killed daemon's), and how often each daemon
  // looks for sessions left unsolved.
  int solve_claim_lease_s = 30;
  int catch_up_interval_s = 5;
  std::vector<ApiToken> tokens;  // empty: no authentication
  bool insecure = false;         // allow a non-loopback listener without tokens
  std::string tls_cert;
  std::string tls_key;
  std::string config_file;
};

// Parses argv (and the environment, and the config file it names). On --help, prints and returns
// exit status 0 in *exit_status; on an error, prints it and sets 2. Returns nullopt in both cases.
std::optional<ServerConfig> LoadServerConfig(int argc, char** argv, std::ostream& out,
                                             std::ostream& err, int* exit_status);

// `config` when it is usable, else why not (e.g. a public listener without tokens; a
// kInvalidInput error whose message is the whole reason).
Result<ServerConfig> ValidateServerConfig(ServerConfig config);

// The background solve workers: solver_threads, or one per core when it is 0.
int SolverWorkers(const ServerConfig& config);

// True for "localhost" and for a numeric address in 127.0.0.0/8 or ::1 (also IPv4-mapped):
// decided by the parsed address, so "127.0.0.1.example.invalid" is not loopback.
bool IsLoopbackHost(const std::string& host);

// The Host names a request may carry (request_guard.h): config.allowed_hosts, or when that is
// empty the loopback names, the listen address (every interface address for 0.0.0.0 and ::) and
// the machine's host name. "*" allows any.
std::vector<std::string> AllowedHostNames(const ServerConfig& config);

}  // namespace handeye
