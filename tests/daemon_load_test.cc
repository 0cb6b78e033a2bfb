// The daemon under load, bounded in time: 16 writers, each with its own keep-alive connection,
// post 500 single pairs apiece into 4 sessions (2 eye-in-hand, 2 eye-to-hand, auto-solve on, so
// background solves run throughout) while 8 pollers read what dashboards and controllers read.
// No error response, no lost or doubled pair, a calibration of all 2000 poses of each session
// close to the simulation's ground truth; latency percentiles and throughput reported as test
// properties.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <sstream>

#include "daemon_fixture.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye::testing {
namespace {

constexpr int kSessions = 4;
constexpr int kWritersPerSession = 4;
constexpr int kWriters = kSessions * kWritersPerSession;  // 16
// Labelled `slow`; under a sanitizer (several times slower per request) a quarter of the pairs.
constexpr int kPairsPerWriter = kSanitized ? 125 : 500;
constexpr int kPairsPerSession = kWritersPerSession * kPairsPerWriter;  // 2000 (500)
constexpr int kPollers = 8;
// cpp-httplib holds one worker per keep-alive connection: with fewer workers than clients, a
// client beyond them waits until another closes (with 16 workers, the old default, writes here
// waited up to 7-17 s). The default of 64 serves the 24 clients; the test runs with it.
// The whole test, start to last check. Measured on two cores shared with other builds: Release
// 9-25 s, AddressSanitizer+UBSan 33-47 s, ThreadSanitizer about 140 s (GCC defines
// __SANITIZE_THREAD__ under -fsanitize=thread).
#if defined(__SANITIZE_THREAD__)
constexpr auto kDeadline = 360s;
#else
constexpr auto kDeadline = 120s;
#endif

std::string Path(const std::string& id, const std::string& rest = "") {
  return "/v1/sessions/" + id + rest;
}

const char* ConfigurationJsonName(Configuration c) {
  return c == Configuration::kEyeInHand ? "eye_in_hand" : "eye_to_hand";
}

// One session's simulated cell: 2000 stops spread as in a real run (tilts up to 40°, positions
// over 30 cm), noise-free, so that the served X can be checked exactly.
struct LoadSession {
  Configuration configuration = Configuration::kEyeInHand;
  SimulatedRun run;
  std::string id;
};

LoadSession SimulateSession(int s) {
  LoadSession session;
  session.configuration = s % 2 == 0 ? Configuration::kEyeInHand : Configuration::kEyeToHand;
  RunScenario scenario;
  scenario.configuration = session.configuration;
  scenario.stops = kPairsPerSession;
  Rng rng(9100 + static_cast<unsigned>(s));
  session.run = SimulateRun(scenario, rng);
  return session;
}

// Writer w's n-th pair of its session: writers of one session interleave over the stops.
std::string PairId(int w, int n) { return "w" + std::to_string(w) + "-" + std::to_string(n); }
std::size_t StopOf(int w, int n) {
  return static_cast<std::size_t>(n) * static_cast<std::size_t>(kWritersPerSession) +
         static_cast<std::size_t>(w % kWritersPerSession);
}

// What one client thread saw: latency of every request (ms) and every answer outside the
// allowed set. Owned by its thread until joined.
struct ClientLog {
  std::vector<double> latency_ms;
  std::vector<std::string> unexpected;

  // Runs `request`, timing it; records the reply when `allowed` rejects it.
  template <typename Request, typename Allowed>
  HttpReply Timed(const std::string& what, Request request, Allowed allowed) {
    const auto start = std::chrono::steady_clock::now();
    const httplib::Result result = request();
    latency_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
    HttpReply reply = ToReply(result);
    if (!allowed(reply)) {
      unexpected.push_back(what + " -> " + std::to_string(reply.status) + " " +
                           reply.body.substr(0, 300));
    }
    return reply;
  }
};

// doc[key] when doc is an object that holds it, else `fallback` (also for an answer that was no
// JSON at all).
template <typename T>
T Field(const json& doc, const char* key, T fallback) {
  return doc.is_object() ? doc.value(key, fallback) : fallback;
}

bool IsJsonOk(const HttpReply& reply) { return reply.status == 200 && reply.doc.is_object(); }

// 409 is allowed only as the not-ready problem of a session without a calibration yet.
bool IsCalibrationOrNotReady(const HttpReply& reply) {
  if (IsJsonOk(reply)) return true;
  if (!reply.IsProblem(409)) return false;
  const std::string type = reply.doc["type"].get<std::string>();
  const std::string suffix = "not-ready";
  return type.size() >= suffix.size() &&
         type.compare(type.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A writer's log and the ids of its pairs answered 201, in order.
struct WriterLog {
  ClientLog http;
  std::vector<std::string> acknowledged;
};

void Writer(const Daemon& daemon, const LoadSession& session, int w,
            std::chrono::steady_clock::time_point deadline, WriterLog& log) {
  httplib::Client client = daemon.Client();
  client.set_keep_alive(true);
  for (int n = 0; n < kPairsPerWriter; ++n) {
    if (std::chrono::steady_clock::now() > deadline) {
      log.http.unexpected.push_back("writer " + std::to_string(w) + ": deadline passed after " +
                                    std::to_string(n) + " pairs");
      return;
    }
    const std::string body = PairJson(session.run.pairs[StopOf(w, n)],
                                      kAllPoseForms[n % std::size(kAllPoseForms)], PairId(w, n))
                                 .dump();
    const HttpReply reply = log.http.Timed(
        "POST " + Path(session.id, "/poses") + " " + PairId(w, n),
        [&] { return client.Post(Path(session.id, "/poses"), body, "application/json"); },
        [](const HttpReply& r) {
          return r.status == 201 && r.doc.is_object() && r.doc.value("accepted", -1) == 1;
        });
    if (reply.status == 201) log.acknowledged.push_back(PairId(w, n));
  }
}

// Until `done`: session, calibration, session list, conditional session (If-None-Match of the
// last ETag seen) and metrics, in turn, over every session.
void Poller(const Daemon& daemon, const std::vector<LoadSession>& sessions, int p,
            const std::atomic<bool>& done, std::chrono::steady_clock::time_point deadline,
            ClientLog& log) {
  httplib::Client client = daemon.Client();
  client.set_keep_alive(true);
  std::map<std::string, std::string> etags;  // session id -> last ETag
  for (int k = p; !done && std::chrono::steady_clock::now() < deadline; ++k) {
    const std::string& id = sessions[static_cast<std::size_t>(k / 5 % kSessions)].id;
    switch (k % 5) {
      case 0: {
        const HttpReply reply = log.Timed(
            "GET " + Path(id), [&] { return client.Get(Path(id)); }, IsJsonOk);
        if (reply.status == 200) etags[id] = reply.Header("ETag");
        break;
      }
      case 1:
        log.Timed(
            "GET " + Path(id, "/calibration"), [&] { return client.Get(Path(id, "/calibration")); },
            IsCalibrationOrNotReady);
        break;
      case 2:
        log.Timed(
            "GET /v1/sessions", [&] { return client.Get("/v1/sessions"); }, IsJsonOk);
        break;
      case 3: {
        const httplib::Headers headers = {{"If-None-Match", etags[id]}};
        const HttpReply reply = log.Timed(
            "GET " + Path(id) + " If-None-Match " + etags[id],
            [&] { return client.Get(Path(id), headers); },
            [](const HttpReply& r) { return IsJsonOk(r) || (r.status == 304 && r.body.empty()); });
        if (reply.status == 200) etags[id] = reply.Header("ETag");
        break;
      }
      case 4:
        log.Timed(
            "GET /metrics", [&] { return client.Get("/metrics"); },
            [](const HttpReply& r) {
              return r.status == 200 &&
                     r.body.find("handeye_poses_stored_total") != std::string::npos;
            });
        break;
    }
  }
}

// Nearest-rank percentile of sorted values (0 for none).
double Percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const auto rank =
      static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

std::string Fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

// Merges the logs of `logs`: latencies sorted; prints and records p50/p95/p99/max as
// `<name>_p50_ms` and so on. Returns the answers outside their allowed sets.
std::vector<std::string> ReportClients(const char* name, const std::vector<ClientLog>& logs) {
  std::vector<double> all;
  std::vector<std::string> unexpected;
  for (const ClientLog& log : logs) {
    all.insert(all.end(), log.latency_ms.begin(), log.latency_ms.end());
    unexpected.insert(unexpected.end(), log.unexpected.begin(), log.unexpected.end());
  }
  std::sort(all.begin(), all.end());
  const double p50 = Percentile(all, 50), p95 = Percentile(all, 95), p99 = Percentile(all, 99);
  const double max = all.empty() ? 0.0 : all.back();
  std::printf(
      "figure: load %-7s %6zu requests, latency ms p50 %.2f p95 %.2f p99 %.2f max %.2f, %zu "
      "unexpected\n",
      name, all.size(), p50, p95, p99, max, unexpected.size());
  const std::string prefix = name;
  ::testing::Test::RecordProperty(prefix + "_requests", static_cast<int>(all.size()));
  ::testing::Test::RecordProperty(prefix + "_p50_ms", Fixed(p50, 3));
  ::testing::Test::RecordProperty(prefix + "_p95_ms", Fixed(p95, 3));
  ::testing::Test::RecordProperty(prefix + "_p99_ms", Fixed(p99, 3));
  ::testing::Test::RecordProperty(prefix + "_max_ms", Fixed(max, 3));
  ::testing::Test::RecordProperty(prefix + "_unexpected", static_cast<int>(unexpected.size()));
  return unexpected;
}

void ExpectNone(const std::vector<std::string>& unexpected, const char* who) {
  EXPECT_TRUE(unexpected.empty()) << unexpected.size() << " unexpected answers to " << who;
  for (std::size_t k = 0; k < std::min<std::size_t>(unexpected.size(), 20); ++k) {
    std::printf("  unexpected: %s\n", unexpected[k].c_str());
  }
}

// The value of the unlabelled sample `name` in Prometheus text (-1 when there is none).
double MetricValue(const std::string& text, const std::string& name) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(name + " ", 0) == 0) return std::stod(line.substr(name.size() + 1));
  }
  return -1.0;
}

// Every pair the session's writers had acknowledged stored exactly once, no id twice, nothing
// beyond what they sent; pose_count agrees. Returns the number stored.
int ExpectEveryAcknowledgedPairOnce(const Daemon& daemon, const LoadSession& session, int s,
                                    const std::vector<WriterLog>& writers) {
  std::size_t acknowledged = 0, sent = 0;
  std::map<std::string, int> stored;  // id -> times stored
  for (const json& pair : daemon.AllPairs(session.id)) ++stored[pair.value("id", "")];
  std::size_t missing = 0, doubled = 0;
  for (int w = s * kWritersPerSession; w < (s + 1) * kWritersPerSession; ++w) {
    const WriterLog& log = writers[static_cast<std::size_t>(w)];
    acknowledged += log.acknowledged.size();
    sent += log.http.latency_ms.size();
    for (const std::string& id : log.acknowledged) missing += stored.count(id) == 0 ? 1 : 0;
  }
  std::size_t count = 0;
  for (const auto& [id, times] : stored) {
    doubled += times > 1 ? 1 : 0;
    count += static_cast<std::size_t>(times);
  }
  EXPECT_EQ(missing, 0u) << "session " << s << ": acknowledged pairs not stored";
  EXPECT_EQ(doubled, 0u) << "session " << s << ": ids stored twice";
  EXPECT_GE(count, acknowledged) << "session " << s;
  EXPECT_LE(count, sent) << "session " << s;
  EXPECT_EQ(Field(daemon.Get(Path(session.id)).doc, "pose_count", -1), static_cast<int>(count))
      << "session " << s;
  return static_cast<int>(count);
}

// The served X against the ground truth. The pairs are exact and every pose form converts
// without loss beyond rounding (daemon_flow_test), so the closed form recovers X to rounding.
void ExpectCloseToTruth(const LoadSession& session, const HttpReply& calibration, int s) {
  const Pose X = PoseFromMatrixJson(calibration.doc["X"]["matrix"]);
  std::printf("session %d (%s): X error %.2e rad %.2e m\n", s,
              ConfigurationJsonName(session.configuration), RotationError(X, session.run.X),
              TranslationError(X, session.run.X));
  EXPECT_TRUE(PosesNear(X, session.run.X, 1e-8, 1e-8)) << "session " << s;
}

// The session's state once no solve is left running; "solving" until `deadline` fails.
std::string SettledState(const Daemon& daemon, const std::string& id,
                         std::chrono::steady_clock::time_point deadline) {
  std::string state;
  do {
    state = Field<std::string>(daemon.Get(Path(id)).doc, "state", "");
    if (state != "solving") return state;
    std::this_thread::sleep_for(10ms);
  } while (std::chrono::steady_clock::now() < deadline);
  return state;
}

// The sessions of the load, created on `daemon`: IDQ (L∞) on consecutive pairs, auto-solve on,
// without the maximum-likelihood refinement. Refining 2000 stops takes seconds per solve, and
// all pairs up to 60 stops (then the selected motions) cost more per readiness check: either
// would time the solver and the readiness diagnosis rather than the daemon's handling of
// concurrent requests.
::testing::AssertionResult CreateSessions(const Daemon& daemon,
                                          std::vector<LoadSession>& sessions) {
  for (int s = 0; s < kSessions; ++s) {
    LoadSession session = SimulateSession(s);
    session.id =
        daemon.CreateSession({{"name", "load " + std::to_string(s)},
                              {"configuration", ConfigurationJsonName(session.configuration)},
                              {"pairing", "consecutive"},
                              {"solver", {{"refine", false}}}});
    if (session.id.empty()) return ::testing::AssertionFailure() << "session " << s;
    sessions.push_back(std::move(session));
  }
  return ::testing::AssertionSuccess();
}

struct LoadLogs {
  std::vector<WriterLog> writers = std::vector<WriterLog>(kWriters);
  std::vector<ClientLog> pollers = std::vector<ClientLog>(kPollers);
  double seconds = 0.0;  // first writer started to last writer done
};

// The writers to the end, the pollers while they write.
LoadLogs RunLoad(const Daemon& daemon, const std::vector<LoadSession>& sessions,
                 std::chrono::steady_clock::time_point deadline) {
  LoadLogs logs;
  std::atomic<bool> writers_done{false};
  std::vector<std::thread> writers, pollers;
  for (int p = 0; p < kPollers; ++p) {
    pollers.emplace_back(Poller, std::cref(daemon), std::cref(sessions), p, std::cref(writers_done),
                         deadline, std::ref(logs.pollers[static_cast<std::size_t>(p)]));
  }
  const auto start = std::chrono::steady_clock::now();
  for (int w = 0; w < kWriters; ++w) {
    writers.emplace_back(Writer, std::cref(daemon),
                         std::cref(sessions[static_cast<std::size_t>(w / kWritersPerSession)]), w,
                         deadline, std::ref(logs.writers[static_cast<std::size_t>(w)]));
  }
  for (std::thread& t : writers) t.join();
  logs.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  writers_done = true;
  for (std::thread& t : pollers) t.join();
  return logs;
}

struct SolveFigures {
  int count = 0;
  double total_ms = 0.0;
  double max_ms = 0.0;
};

// After the load: every acknowledged pair once, a calibration of all of them near the truth
// (waiting for it until `deadline`), no solve left running; adds the session's solve history to
// `solves`.
void CheckSessionAfterLoad(const Daemon& daemon, const LoadSession& session, int s,
                           const LoadLogs& logs, std::chrono::steady_clock::time_point deadline,
                           SolveFigures& solves) {
  const int stored = ExpectEveryAcknowledgedPairOnce(daemon, session, s, logs.writers);
  const auto remaining = std::chrono::duration_cast<std::chrono::milliseconds>(
      deadline - std::chrono::steady_clock::now());
  const HttpReply calibration = daemon.WaitForCalibration(session.id, stored, remaining);
  if (calibration.status != 200 || Field(calibration.doc, "pose_count", -1) != stored) {
    ADD_FAILURE() << "session " << s
                  << ": no calibration of all its poses before the deadline: status "
                  << calibration.status << ", pose_count "
                  << Field(calibration.doc, "pose_count", -1) << " of " << stored;
  } else {
    ExpectCloseToTruth(session, calibration, s);
  }
  EXPECT_EQ(SettledState(daemon, session.id, deadline), "solved") << "session " << s;
  const HttpReply history = daemon.Get(Path(session.id, "/solves?limit=1000"));
  EXPECT_EQ(history.status, 200) << history.body;
  for (const json& solve : Field(history.doc, "solves", json::array())) {
    const double ms = solve.value("duration_ms", 0.0);
    ++solves.count;
    solves.total_ms += ms;
    solves.max_ms = std::max(solves.max_ms, ms);
  }
}

// The daemon stopped cleanly, and no sanitizer reported anything in its log.
void ExpectCleanExit(Daemon& daemon) {
  EXPECT_EQ(daemon.Stop(SIGTERM), 0) << daemon.Log();
  const std::string log = daemon.Log();
  for (const char* report : {"WARNING: ThreadSanitizer", "ERROR: AddressSanitizer",
                             "ERROR: LeakSanitizer", "runtime error:"}) {
    EXPECT_EQ(log.find(report), std::string::npos) << "handeyed's log:\n" << log;
  }
}

TEST(DaemonLoadTest, SixteenWritersAndEightPollersLoseNothing) {
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + kDeadline;
  Daemon daemon;
  // The default configuration: durable (an fsync per acknowledged pair), 64 HTTP workers.
  ASSERT_TRUE(daemon.Start());
  std::vector<LoadSession> sessions;
  ASSERT_TRUE(CreateSessions(daemon, sessions));

  const LoadLogs logs = RunLoad(daemon, sessions, deadline);
  int pairs_posted = 0;  // answered 201
  for (const WriterLog& log : logs.writers)
    pairs_posted += static_cast<int>(log.acknowledged.size());
  EXPECT_EQ(pairs_posted, kWriters * kPairsPerWriter);
  std::printf("figure: load: %d pairs by %d writers (with %d pollers) in %.2f s: %.0f pairs/s\n",
              pairs_posted, kWriters, kPollers, logs.seconds, pairs_posted / logs.seconds);
  ::testing::Test::RecordProperty("pairs_posted", pairs_posted);
  ::testing::Test::RecordProperty("load_seconds", Fixed(logs.seconds, 3));
  ::testing::Test::RecordProperty("pairs_per_second", Fixed(pairs_posted / logs.seconds, 0));
  std::vector<ClientLog> writer_http;
  for (const WriterLog& log : logs.writers) writer_http.push_back(log.http);
  ExpectNone(ReportClients("writes", writer_http), "writers");
  ExpectNone(ReportClients("polls", logs.pollers), "pollers");
  EXPECT_EQ(MetricValue(daemon.Get("/metrics").body, "handeye_poses_stored_total"), pairs_posted);

  SolveFigures solves;
  for (int s = 0; s < kSessions; ++s) {
    CheckSessionAfterLoad(daemon, sessions[static_cast<std::size_t>(s)], s, logs, deadline, solves);
  }
  const double wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "figure: load: %d background solves (%.0f ms in all, the longest %.0f ms); %.2f s for the "
      "test\n",
      solves.count, solves.total_ms, solves.max_ms, wall_seconds);
  ::testing::Test::RecordProperty("solves", solves.count);
  ::testing::Test::RecordProperty("solve_ms_total", Fixed(solves.total_ms, 1));
  ::testing::Test::RecordProperty("solve_ms_max", Fixed(solves.max_ms, 1));
  ::testing::Test::RecordProperty("wall_seconds", Fixed(wall_seconds, 3));
  EXPECT_GE(solves.count, kSessions);
  EXPECT_TRUE(std::chrono::steady_clock::now() < deadline)
      << "the test took longer than its deadline of " << kDeadline.count() << " s";
  ExpectCleanExit(daemon);
}

}  // namespace
}  // namespace handeye::testing
