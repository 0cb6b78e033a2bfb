// A PostgreSQL server for the tests of one binary: initdb in a temporary directory, started on a
// free loopback port (its unix socket in that directory too), one fresh database per Database()
// call; stopped and removed when the binary exits. PostgreSQL refuses to run as root, so as root
// the server's commands run as `nobody` (setpriv) in a directory given to that user. Where the
// PostgreSQL binaries are absent, Shared() answers nullptr and SkipReason() says why: tests then
// GTEST_SKIP with it.
//
// The binaries are looked for in $HANDEYE_PG_BINDIR, /usr/lib/postgresql/<version>/bin (Debian),
// then PATH. The server runs with fsync off: the tests check the store's logic, not the disk's.
#pragma once

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "free_port.h"

namespace handeye::testing {

class PostgresServer {
 public:
  // The binary's server, started on first use; nullptr when PostgreSQL is absent or would not
  // start (SkipReason() says which).
  static PostgresServer* Shared() {
    static std::once_flag once;
    std::call_once(once, [] {
      auto server = std::unique_ptr<PostgresServer>(new PostgresServer());
      if (server->Start()) {
        Instance() = std::move(server);
      } else {
        SkipReasonText() = server->failure_;
      }
    });
    return Instance().get();
  }
  static std::string SkipReason() { return SkipReasonText(); }

  ~PostgresServer() {
    Stop();
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  PostgresServer(const PostgresServer&) = delete;
  PostgresServer& operator=(const PostgresServer&) = delete;

  // A new, empty database; returns its URI (postgresql://handeye@127.0.0.1:PORT/NAME).
  std::string Database() {
    const std::string name = "handeye_test_" + std::to_string(++databases_);
    const std::string command = Client("createdb") + " " + name;
    if (std::system(command.c_str()) != 0) ADD_FAILURE() << "createdb " << name << " failed";
    return Uri(name);
  }
  std::string Uri(const std::string& database) const {
    return "postgresql://handeye@127.0.0.1:" + std::to_string(port_) + "/" + database;
  }
  // Runs `sql` with psql on `database`; returns its output (unaligned, tuples only).
  std::string Psql(const std::string& database, const std::string& sql) const {
    const std::string out = dir_ + "/psql.out";
    const std::string command = Client("psql") + " -X -q -A -t -d " + database + " -c " +
                                Quote(sql) + " > " + out + " 2>&1";
    const int status = std::system(command.c_str());
    std::ifstream in(out);
    std::stringstream text;
    text << in.rdbuf();
    if (status != 0) ADD_FAILURE() << "psql failed: " << text.str();
    return text.str();
  }

  // Stops the server at once (as a crash would, for tests of an unreachable database) and starts
  // it again on the same port and data.
  void Stop() {
    if (!running_) return;
    Run(AsOwner(Bin("pg_ctl") + " -D " + data() + " -m immediate -w stop") + " > /dev/null 2>&1");
    running_ = false;
  }
  bool Restart() {
    Stop();
    return StartServer();
  }

  int port() const { return port_; }
  const std::string& bindir() const { return bindir_; }

 private:
  PostgresServer() = default;

  static std::unique_ptr<PostgresServer>& Instance() {
    static std::unique_ptr<PostgresServer> instance;
    return instance;
  }
  static std::string& SkipReasonText() {
    static std::string reason;
    return reason;
  }

  static std::string Quote(const std::string& text) {
    std::string quoted = "'";
    for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
  }
  static int Run(const std::string& command) { return std::system(command.c_str()); }

  static std::string FindBindir() {
    namespace fs = std::filesystem;
    if (const char* env = std::getenv("HANDEYE_PG_BINDIR"); env != nullptr && *env != '\0') {
      return fs::exists(fs::path(env) / "initdb") ? env : "";
    }
    for (const int version : {17, 16, 15, 14, 13}) {
      const fs::path bin = fs::path("/usr/lib/postgresql") / std::to_string(version) / "bin";
      if (fs::exists(bin / "initdb") && fs::exists(bin / "pg_ctl")) return bin.string();
    }
    if (const char* path = std::getenv("PATH"); path != nullptr) {
      std::stringstream dirs(path);
      for (std::string dir; std::getline(dirs, dir, ':');) {
        if (fs::exists(fs::path(dir) / "initdb") && fs::exists(fs::path(dir) / "pg_ctl")) {
          return dir;
        }
      }
    }
    return "";
  }

  std::string Bin(const std::string& name) const { return bindir_ + "/" + name; }
  std::string data() const { return dir_ + "/data"; }
  // The server's commands run as its owner: `nobody` when we are root.
  std::string AsOwner(const std::string& command) const {
    return geteuid() == 0 ? "setpriv --reuid=nobody --regid=nogroup --clear-groups " + command
                          : command;
  }
  std::string Client(const std::string& name) const {
    return Bin(name) + " -h 127.0.0.1 -p " + std::to_string(port_) + " -U handeye";
  }

  bool Start() {
    bindir_ = FindBindir();
    if (bindir_.empty()) {
      failure_ =
          "PostgreSQL is not installed (no initdb and pg_ctl in $HANDEYE_PG_BINDIR, "
          "/usr/lib/postgresql/*/bin or PATH; Debian: apt-get install postgresql)";
      return false;
    }
    std::string pattern =
        (std::filesystem::temp_directory_path() / "handeye-postgres-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      failure_ = "mkdtemp failed";
      return false;
    }
    dir_ = pattern;
    if (geteuid() == 0 && Run("chown nobody:nogroup " + dir_) != 0) {
      failure_ = "cannot give " + dir_ + " to nobody";
      return false;
    }
    const std::string init = AsOwner(Bin("initdb") + " -D " + data() +
                                     " -U handeye --auth=trust -E UTF8 --no-locale --no-sync") +
                             " > " + dir_ + "/initdb.log 2>&1";
    if (Run(init) != 0) {
      failure_ = "initdb failed (see " + dir_ + "/initdb.log)";
      return false;
    }
    return StartServer();
  }

  bool StartServer() {
    for (int attempt = 0; attempt < 5; ++attempt) {  // the free port may be taken meanwhile
      if (port_ <= 0 || attempt > 0) port_ = FreePort();
      const std::string options = "-p " + std::to_string(port_) + " -k " + dir_ +
                                  " -c listen_addresses=127.0.0.1 -c fsync=off"
                                  " -c full_page_writes=off -c max_connections=200";
      const std::string start = AsOwner(Bin("pg_ctl") + " -D " + data() + " -l " + dir_ +
                                        "/server.log -w -t 30 -o \"" + options + "\" start") +
                                " > /dev/null 2>&1";
      if (Run(start) == 0) {
        running_ = true;
        return true;
      }
    }
    failure_ = "pg_ctl start failed (see " + dir_ + "/server.log)";
    return false;
  }

  std::string bindir_;
  std::string dir_;
  std::string failure_;
  int port_ = -1;
  bool running_ = false;
  int databases_ = 0;
};

}  // namespace handeye::testing
