// The real `handeyed` binary for integration tests: started on an ephemeral loopback port with a
// database in a temporary directory, stopped with a signal, restarted on the same database; an
// HTTP client helper that answers status, headers and the parsed JSON body. Pose pairs in every
// pose form of docs/conventions.md come with it (daemon_poses.h).
#pragma once

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "daemon_poses.h"
#include "free_port.h"
#include "server/httplib_include.h"

namespace handeye::testing {

using nlohmann::json;
using namespace std::chrono_literals;

// cpp-httplib's client writes with plain send(): a request written to a connection the daemon has
// just closed (a test stopping it, a SIGKILL) would kill the test process with SIGPIPE, and its
// output with it. Every test program that includes this ignores SIGPIPE: the write fails instead.
inline const bool kSigpipeIgnored = [] {
  std::signal(SIGPIPE, SIG_IGN);
  return true;
}();

inline std::string DaemonBinary() { return std::string(HANDEYE_BINARY_DIR) + "/server/handeyed"; }

// One HTTP exchange. status 0: no response (connection refused or reset).
struct HttpReply {
  int status = 0;
  std::string body;
  json doc;  // the parsed body; discarded when it is not JSON
  httplib::Headers headers;

  std::string Header(const std::string& name) const {
    const auto it = headers.find(name);
    return it == headers.end() ? "" : it->second;
  }
  // A problem+json document as api/openapi.yaml describes it, with `status` equal to the HTTP
  // status.
  ::testing::AssertionResult IsProblem(int expected_status) const {
    if (status != expected_status) {
      return ::testing::AssertionFailure()
             << "status " << status << ", expected " << expected_status << "; body: " << body;
    }
    if (Header("Content-Type").rfind("application/problem+json", 0) != 0) {
      return ::testing::AssertionFailure()
             << "content type '" << Header("Content-Type") << "'; body: " << body;
    }
    if (!doc.is_object() || !doc.contains("type") || !doc["type"].is_string() ||
        !doc.contains("title") || !doc.contains("detail") || doc.value("status", 0) != status) {
      return ::testing::AssertionFailure() << "not a problem document: " << body;
    }
    return ::testing::AssertionSuccess();
  }
  // The same, with an error at JSON pointer `path` in its `errors`.
  ::testing::AssertionResult IsProblem(int expected_status, const std::string& path) const {
    if (::testing::AssertionResult problem = IsProblem(expected_status); !problem) return problem;
    for (const json& error : doc.value("errors", json::array())) {
      if (error.value("path", "") == path) return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << "no error at " << path << "; body: " << body;
  }
};

inline HttpReply ToReply(const httplib::Result& result) {
  HttpReply reply;
  if (!result) return reply;
  reply.status = result->status;
  reply.body = result->body;
  reply.headers = result->headers;
  reply.doc = json::parse(reply.body, nullptr, false);
  return reply;
}

// handeyed run to completion (for refused starts): exit status (128 + signal when killed) and
// everything it wrote.
struct DaemonExit {
  int status = -1;
  std::string output;
};

inline int ExitStatusOf(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return 128 + WTERMSIG(wait_status);
  return -1;
}

// fork + exec of handeyed with `args`, stdout and stderr appended to `log_path`.
inline pid_t SpawnDaemon(const std::vector<std::string>& args, const std::string& log_path) {
  std::vector<std::string> all = {DaemonBinary()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Waits up to `timeout` for `pid`; SIGKILL after it. Returns ExitStatusOf.
inline int WaitForExit(pid_t pid, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int wait_status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &wait_status, WNOHANG);
    if (done == pid) return ExitStatusOf(wait_status);
    if (done < 0) return -1;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &wait_status, 0);
      ADD_FAILURE() << "handeyed did not exit in time; killed";
      return ExitStatusOf(wait_status);
    }
    std::this_thread::sleep_for(5ms);
  }
}

inline std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A handeyed process with its own temporary directory (database, log, config files).
class Daemon {
 public:
  Daemon() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "handeyed-test-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) ADD_FAILURE() << "mkdtemp failed";
    dir_ = pattern;
  }
  ~Daemon() {
    if (running()) Stop(SIGKILL);
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  // Starts on a fresh port with --db in the temporary directory (or set_db's) and `flags` after
  // them; waits (10 s at most) until /healthz answers 200.
  ::testing::AssertionResult Start(std::vector<std::string> flags = {}) {
    flags_ = flags;
    port_ = FreePort();
    std::vector<std::string> args = {"--listen", "127.0.0.1:" + std::to_string(port_), "--db",
                                     db_.empty() ? db_path() : db_};
    args.insert(args.end(), flags.begin(), flags.end());
    pid_ = SpawnDaemon(args, log_path());
    if (pid_ <= 0) return ::testing::AssertionFailure() << "fork failed";
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < deadline) {
      int wait_status = 0;
      if (waitpid(pid_, &wait_status, WNOHANG) == pid_) {
        pid_ = -1;
        return ::testing::AssertionFailure()
               << "handeyed exited with " << ExitStatusOf(wait_status) << ":\n"
               << Log();
      }
      if (Probe(std::find(flags.begin(), flags.end(), "--tls-cert") != flags.end())) {
        return ::testing::AssertionSuccess();
      }
      std::this_thread::sleep_for(10ms);
    }
    return ::testing::AssertionFailure() << "handeyed did not answer /healthz:\n" << Log();
  }

  // GET /healthz answers 200 (over HTTPS, without checking the certificate, when `tls`).
  bool Probe(bool tls) const {
    std::unique_ptr<httplib::ClientImpl> probe;
    if (tls) {
      auto client = std::make_unique<httplib::SSLClient>("127.0.0.1", port_);
      client->enable_server_certificate_verification(false);
      probe = std::move(client);
    } else {
      probe = std::make_unique<httplib::ClientImpl>("127.0.0.1", port_);
    }
    probe->set_connection_timeout(0, 200000);
    auto res = probe->Get("/healthz");
    return res && res->status == 200;
  }

  // Sends `signal` and waits for the exit; returns its status (0 after a graceful stop).
  int Stop(int signal = SIGTERM) {
    if (!running()) return -1;
    kill(pid_, signal);
    const int status = WaitForExit(pid_, 20s);
    pid_ = -1;
    return status;
  }

  // SIGTERM (expecting exit 0), then a start on the same database with the same flags.
  ::testing::AssertionResult Restart() {
    const int status = Stop(SIGTERM);
    if (status != 0)
      return ::testing::AssertionFailure() << "exit status " << status << "\n" << Log();
    return Start(flags_);
  }

  bool running() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  int port() const { return port_; }
  const std::string& dir() const { return dir_; }
  std::string db_path() const { return dir_ + "/handeye.db"; }
  std::string log_path() const { return dir_ + "/handeyed.log"; }
  std::string Log() const { return ReadWholeFile(log_path()); }

  // A file in the temporary directory; returns its path.
  std::string WriteFile(const std::string& name, const std::string& content) const {
    std::string path = dir_ + "/" + name;
    std::ofstream(path) << content;
    return path;
  }

  // The --db the next Start passes instead of db_path(): e.g. a PostgreSQL URI shared by several
  // daemons (tests/postgres_fixture.h).
  void set_db(std::string db) { db_ = std::move(db); }

  // The bearer token every request of this fixture sends ("" = none).
  void set_token(std::string token) { token_ = std::move(token); }

  httplib::Client Client() const {
    httplib::Client client("127.0.0.1", port_);
    client.set_connection_timeout(2, 0);
    client.set_read_timeout(20, 0);
    client.set_write_timeout(20, 0);
    // cpp-httplib writes headers and body separately: without this, Nagle's algorithm and the
    // daemon's delayed ACK cost 40 ms per POST.
    client.set_tcp_nodelay(true);
    if (!token_.empty()) client.set_bearer_token_auth(token_);
    return client;
  }

  HttpReply Send(const std::string& method, const std::string& path, const std::string& body = "",
                 const std::string& content_type = "", const httplib::Headers& headers = {}) const {
    httplib::Client client = Client();
    httplib::Request req;
    req.method = method;
    req.path = path;
    req.headers = headers;
    if (!content_type.empty()) req.set_header("Content-Type", content_type);
    if (!token_.empty()) req.set_header("Authorization", "Bearer " + token_);
    req.body = body;
    return ToReply(client.send(req));
  }
  HttpReply Get(const std::string& path, const httplib::Headers& headers = {}) const {
    return Send("GET", path, "", "", headers);
  }
  HttpReply Post(const std::string& path, const json& body) const {
    return Send("POST", path, body.dump(), "application/json");
  }
  HttpReply Patch(const std::string& path, const json& body) const {
    return Send("PATCH", path, body.dump(), "application/json");
  }
  HttpReply Delete(const std::string& path) const { return Send("DELETE", path); }

  // POST /v1/sessions; returns the new id ("" and a test failure otherwise).
  std::string CreateSession(const json& body) const {
    const HttpReply reply = Post("/v1/sessions", body);
    EXPECT_EQ(reply.status, 201) << reply.body;
    return reply.status == 201 ? reply.doc.value("id", "") : "";
  }

  // Every stored pair of a session, following next_cursor.
  std::vector<json> AllPairs(const std::string& session_id) const {
    std::vector<json> pairs;
    std::string cursor;
    for (int page = 0; page < 1000; ++page) {
      const HttpReply reply = Get("/v1/sessions/" + session_id + "/poses?limit=1000" +
                                  (cursor.empty() ? "" : "&cursor=" + cursor));
      EXPECT_EQ(reply.status, 200) << reply.body;
      if (reply.status != 200) break;
      for (const json& pair : reply.doc["pairs"]) pairs.push_back(pair);
      if (reply.doc["next_cursor"].is_null()) break;
      cursor = reply.doc["next_cursor"].get<std::string>();
    }
    return pairs;
  }

  // Polls GET .../calibration until it answers 200 with `pose_count` poses (any count when < 0),
  // for up to `timeout`. Returns the last reply.
  HttpReply WaitForCalibration(const std::string& session_id, int pose_count,
                               std::chrono::milliseconds timeout = 10s) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    HttpReply reply;
    do {
      reply = Get("/v1/sessions/" + session_id + "/calibration");
      if (reply.status == 200 &&
          (pose_count < 0 || reply.doc.value("pose_count", -1) == pose_count))
        return reply;
      std::this_thread::sleep_for(5ms);
    } while (std::chrono::steady_clock::now() < deadline);
    return reply;
  }

 private:
  std::string dir_;
  std::string db_;
  std::string token_;
  std::vector<std::string> flags_;
  int port_ = -1;
  pid_t pid_ = -1;
};

// One daemon for a whole test suite, for tests that neither crash nor restart it (durability
// normal: a test suite's data need not survive a power cut). Base is ::testing::Test or a
// ::testing::TestWithParam<T>.
template <typename Base = ::testing::Test>
class SharedDaemonTest : public Base {
 protected:
  static void SetUpTestSuite() {
    daemon_ = std::make_unique<Daemon>();
    ASSERT_TRUE(daemon_->Start({"--durability", "normal"}));
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(daemon_->Stop(SIGTERM), 0) << daemon_->Log();
    daemon_.reset();
  }
  void SetUp() override { ASSERT_TRUE(daemon_ && daemon_->running()); }

  static inline std::unique_ptr<Daemon> daemon_;
};

}  // namespace handeye::testing
