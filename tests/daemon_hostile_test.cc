// Hostile input against the real daemon: oversized and deeply nested bodies, bytes that are not
// UTF-8, numbers no double holds, arrays of absurd length, path traversal and SQL fragments in ids,
// and the basic forms of HTTP/1.1 request smuggling. For every case:
//   - the answer is a 4xx problem+json document whose `detail` names the field (JSON pointer) or
//     the reason, and whose body is valid UTF-8 and valid JSON;
//   - afterwards /healthz answers 200 and another client's normal request succeeds;
//   - a pre-filled session (its pairs, its document, its calibration) is unchanged.
// Cases that must be accepted (SQL fragments in free-text names and ids) are stored byte for byte.
// One handeyed process, with a 4 MiB body limit, serves the whole suite.
#include <gtest/gtest.h>
#include <poll.h>

#include <filesystem>
#include <memory>
#include <set>

#include "daemon_fixture.h"
#include "solver/simulation.h"

namespace handeye::testing {
namespace {

constexpr std::size_t kBodyLimit = 4u << 20;
constexpr std::size_t kNesting = 100000;

// An independent check of RFC 3629 UTF-8 (no overlong forms, no surrogates, nothing above
// U+10FFFF); the daemon's escaping is what it tests.
bool IsValidUtf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    std::uint32_t code = 0;
    if (c < 0x80) {
      n = 1, code = c;
    } else if ((c & 0xE0) == 0xC0) {
      n = 2, code = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      n = 3, code = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      n = 4, code = c & 0x07;
    } else {
      return false;
    }
    if (i + n > s.size()) return false;
    for (std::size_t k = 1; k < n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if ((b & 0xC0) != 0x80) return false;
      code = (code << 6) | (b & 0x3F);
    }
    const std::uint32_t least[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < least[n] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
    i += n;
  }
  return true;
}

// One exchange over a raw socket, for what cpp-httplib's client will not send (broken framing,
// 100 KB request lines): the first response, how many responses came back, whether the daemon
// closed the connection, and how long it took.
struct RawReply {
  int status = 0;
  std::string content_type;
  std::string body;
  json doc;
  int responses = 0;
  bool closed = false;
  std::chrono::milliseconds elapsed{0};
};

// Sends `request` (stopping quietly if the daemon closes first), then reads for up to `timeout`:
// until the daemon closes the connection, or, unless `until_close`, until one whole response
// (by its Content-Length) is in.
RawReply RawExchange(int port, const std::string& request, bool until_close = true,
                     std::chrono::milliseconds timeout = 5s) {
  RawReply reply;
  const auto start = std::chrono::steady_clock::now();
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (fd < 0 || connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ADD_FAILURE() << "cannot connect to port " << port;
    if (fd >= 0) close(fd);
    return reply;
  }
  for (std::size_t sent = 0; sent < request.size();) {
    const ssize_t n = send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;  // the daemon answered and closed before reading everything
    sent += static_cast<std::size_t>(n);
  }
  std::string received;
  const auto deadline = start + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    pollfd p{fd, POLLIN, 0};
    if (left.count() <= 0 || poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
    char buffer[65536];
    const ssize_t n = recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) {
      reply.closed = true;
      break;
    }
    received.append(buffer, static_cast<std::size_t>(n));
    const std::size_t head_end = received.find("\r\n\r\n");
    if (until_close || head_end == std::string::npos) continue;
    const std::string head = received.substr(0, head_end);
    const std::size_t at = head.find("Content-Length: ");
    const std::size_t length = at == std::string::npos ? 0 : std::stoul(head.substr(at + 16));
    if (received.size() >= head_end + 4 + length) break;
  }
  close(fd);
  reply.elapsed = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::steady_clock::now() - start);
  for (std::size_t at = received.find("HTTP/1.1 "); at != std::string::npos;
       at = received.find("HTTP/1.1 ", at + 1)) {
    ++reply.responses;
  }
  const std::size_t head_end = received.find("\r\n\r\n");
  if (received.rfind("HTTP/1.1 ", 0) != 0 || head_end == std::string::npos) return reply;
  reply.status = std::atoi(received.c_str() + 9);
  const std::string head = received.substr(0, head_end);
  const std::size_t at = head.find("Content-Length: ");
  const std::size_t length = at == std::string::npos ? 0 : std::stoul(head.substr(at + 16));
  reply.body = received.substr(head_end + 4, length);
  if (const std::size_t type = head.find("Content-Type: "); type != std::string::npos) {
    reply.content_type = head.substr(type + 14, head.find("\r\n", type) - type - 14);
  }
  reply.doc = json::parse(reply.body, nullptr, false);
  return reply;
}

std::string Nested(std::size_t depth, bool objects) {
  std::string text;
  text.reserve(depth * 6 + 1);
  for (std::size_t k = 0; k < depth; ++k) text += objects ? "{\"a\":" : "[";
  text += objects ? "1" : "";
  for (std::size_t k = 0; k < depth; ++k) text += objects ? "}" : "]";
  return text;
}

std::string Repeated(const std::string& item, std::size_t count, const std::string& separator) {
  std::string text;
  text.reserve((item.size() + separator.size()) * count);
  for (std::size_t k = 0; k < count; ++k) text += (k ? separator : "") + item;
  return text;
}

// A pair in rotation-vector form as JSON text, `translation` spliced in verbatim.
std::string PairText(const std::string& translation) {
  return R"({"robot": {"translation": )" + translation +
         R"(, "rotation_vector": [0, 0, 0]}, "camera": {"translation": [0, 0, 0.5], )"
         R"("rotation_vector": [0, 0, 0]}})";
}

// The stored state a hostile request must leave alone.
struct Snapshot {
  std::vector<json> pairs;
  json session;
  json calibration;
  bool operator==(const Snapshot&) const = default;
};

class DaemonHostileTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    signal(SIGPIPE, SIG_IGN);  // writes to a connection the daemon closed fail, not kill
    daemon_ = std::make_unique<Daemon>();
    ASSERT_TRUE(
        daemon_->Start({"--durability", "normal", "--body-limit", std::to_string(kBodyLimit)}));
    // The pre-filled session: pairs with client ids, one manual solve, no background work.
    reference_ = daemon_->CreateSession({{"name", "reference"},
                                         {"configuration", "eye_in_hand"},
                                         {"auto_solve", {{"enabled", false}}}});
    ASSERT_FALSE(reference_.empty());
    Rng rng(11);
    RunScenario scenario;
    scenario.stops = 8;
    const SimulatedRun run = SimulateRun(scenario, rng);
    json pairs = json::array();
    for (std::size_t k = 0; k < run.pairs.size(); ++k) {
      pairs.push_back(PairJson(run.pairs[k], PoseForm::kQuaternion, "stop-" + std::to_string(k)));
    }
    ASSERT_EQ(daemon_->Post(Ref("/poses"), {{"pairs", pairs}}).status, 201);
    ASSERT_EQ(daemon_->Post(Ref("/solve"), json::object()).status, 200);
    snapshot_ = TakeSnapshot();
    ASSERT_EQ(snapshot_.pairs.size(), 8u);
    files_ = DaemonFiles();
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(daemon_->Stop(SIGTERM), 0) << daemon_->Log();
    daemon_.reset();
  }
  void SetUp() override { ASSERT_TRUE(daemon_ && daemon_->running()); }

  static std::string Ref(const std::string& rest = "") {
    return "/v1/sessions/" + reference_ + rest;
  }
  // A fresh session for requests that are meant to store something.
  static std::string Scratch(const std::string& name = "scratch") {
    return daemon_->CreateSession(
        {{"name", name}, {"configuration", "eye_in_hand"}, {"auto_solve", {{"enabled", false}}}});
  }

  static Snapshot TakeSnapshot() {
    return {daemon_->AllPairs(reference_), daemon_->Get(Ref()).doc,
            daemon_->Get(Ref("/calibration")).doc};
  }
  // The daemon's own directory: the database and its journal files and the log, nothing else.
  static std::set<std::string> DaemonFiles() {
    std::set<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(daemon_->dir())) {
      names.insert(entry.path().filename().string());
    }
    return names;
  }

  // The invariants of every case, after the hostile request.
  static void ExpectUnharmed() {
    EXPECT_EQ(daemon_->Get("/healthz").status, 200);
    const HttpReply other = daemon_->Get("/v1/sessions?limit=5");  // a new client and connection
    EXPECT_EQ(other.status, 200) << other.body;
    EXPECT_TRUE(TakeSnapshot() == snapshot_) << "the pre-filled session changed";
  }

  // A 4xx problem with `status`, valid UTF-8 and JSON, whose detail contains `detail_part`; then
  // the invariants.
  static void ExpectRefused(const HttpReply& reply, int status, const std::string& detail_part) {
    EXPECT_TRUE(reply.IsProblem(status));
    ExpectCleanProblemBody(reply.body, detail_part);
    ExpectUnharmed();
  }
  static void ExpectRefused(const RawReply& reply, int status, const std::string& detail_part) {
    EXPECT_EQ(reply.status, status) << reply.body;
    EXPECT_EQ(reply.responses, 1) << "the unread body must not be taken for another request";
    EXPECT_EQ(Member(reply.doc, "status"), status) << reply.body;
    EXPECT_EQ(reply.content_type, "application/problem+json");
    ExpectCleanProblemBody(reply.body, detail_part);
    ExpectUnharmed();
  }
  static void ExpectCleanProblemBody(const std::string& body, const std::string& detail_part) {
    EXPECT_TRUE(IsValidUtf8(body)) << body;
    ASSERT_TRUE(json::accept(body)) << body;
    const std::string detail = Member(json::parse(body), "detail", std::string());
    EXPECT_NE(detail.find(detail_part), std::string::npos)
        << "detail '" << detail << "' does not mention '" << detail_part << "'";
  }
  // doc[key], or `otherwise` when doc is no object or lacks it (a test must not throw).
  template <typename T = int>
  static T Member(const json& doc, const char* key, T otherwise = T()) {
    return doc.is_object() && doc.contains(key) ? doc[key].get<T>() : otherwise;
  }
  // The path of the first field error.
  static std::string ErrorPath(const HttpReply& reply) {
    return reply.doc.contains("errors") ? reply.doc["errors"][0].value("path", "?") : "(none)";
  }

  static std::unique_ptr<Daemon> daemon_;
  static std::string reference_;
  static Snapshot snapshot_;
  static std::set<std::string> files_;
};
std::unique_ptr<Daemon> DaemonHostileTest::daemon_;
std::string DaemonHostileTest::reference_;
Snapshot DaemonHostileTest::snapshot_;
std::set<std::string> DaemonHostileTest::files_;

// --- Oversized bodies --------------------------------------------------------------------------

TEST_F(DaemonHostileTest, DeclaredTenGigabytesIs413AtOnce) {
  for (const std::string& path : {Ref("/poses"), std::string("/v1/sessions"), Ref("/solve")}) {
    SCOPED_TRACE(path);
    const RawReply reply =
        RawExchange(daemon_->port(),
                    "POST " + path +
                        " HTTP/1.1\r\nHost: localhost\r\n"
                        "Content-Type: application/json\r\nContent-Length: 10000000000\r\n\r\n");
    EXPECT_LT(reply.elapsed, 1s) << "413 must not wait for the body";
    EXPECT_TRUE(reply.closed);
    ExpectRefused(reply, 413, "limit of " + std::to_string(kBodyLimit) + " bytes");
  }
}

TEST_F(DaemonHostileTest, BodyJustOverTheLimitIs413AndAtTheLimitIsServed) {
  // Refused at the headers: the client is still sending, so a raw socket reads the answer.
  auto post = [](const std::string& path, const std::string& body) {
    return RawExchange(daemon_->port(), "POST " + path +
                                            " HTTP/1.1\r\nHost: localhost\r\nContent-Type: "
                                            "application/json\r\nContent-Length: " +
                                            std::to_string(body.size()) + "\r\n\r\n" + body);
  };
  const std::string pair = PairText("[0.1, 0.2, 0.3]");
  ExpectRefused(post(Ref("/poses"), pair + std::string(kBodyLimit + 1 - pair.size(), ' ')), 413,
                "limit of " + std::to_string(kBodyLimit));
  const std::string session = R"({"configuration": "eye_in_hand", "name": ")";
  ExpectRefused(
      post("/v1/sessions", session + std::string(kBodyLimit - 1 - session.size(), 'n') + "\"}"),
      413, "limit of");
  const std::string scratch = Scratch();
  const std::string exact = pair + std::string(kBodyLimit - pair.size(), ' ');
  EXPECT_EQ(
      daemon_->Send("POST", "/v1/sessions/" + scratch + "/poses", exact, "application/json").status,
      201);
  ExpectUnharmed();
}

TEST_F(DaemonHostileTest, ChunkedBodyOverTheLimitIs413OnEveryRoute) {
  // cpp-httplib bounds only a declared Content-Length: a chunked body to a route without its own
  // reader used to be read whole, whatever its size.
  std::string chunks;
  const std::string piece(std::size_t{64} * 1024, ' ');
  for (std::size_t sent = 0; sent <= kBodyLimit; sent += piece.size()) {
    chunks += "10000\r\n" + piece + "\r\n";
  }
  chunks += "0\r\n\r\n";
  for (const std::string& path :
       {std::string("/v1/sessions"), Ref("/poses"), Ref("/poses/0"), Ref("/solve")}) {
    SCOPED_TRACE(path);
    const std::string method = path == Ref("/poses/0") ? "PATCH" : "POST";
    const RawReply reply = RawExchange(
        daemon_->port(), method + " " + path +
                             " HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\n"
                             "Transfer-Encoding: chunked\r\n\r\n" +
                             chunks);
    EXPECT_TRUE(reply.closed);
    ExpectRefused(reply, 413, "limit of");
  }
}

TEST_F(DaemonHostileTest, NdjsonLineBeyondTheLimitIs413AndSaysWhatWasStored) {
  const std::string scratch = Scratch();
  std::string stream;
  for (int k = 0; k < 5; ++k) stream += PairText("[0, 0, " + std::to_string(k) + "]") + "\n";
  stream += R"({"id": ")" + std::string(kBodyLimit, 'i') + "\"}\n";  // one line past the limit
  std::string chunked;
  for (std::size_t at = 0; at < stream.size(); at += std::size_t{32} * 1024) {
    const std::string piece = stream.substr(at, std::size_t{32} * 1024);
    char size[16];
    std::snprintf(size, sizeof size, "%zx", piece.size());
    chunked += size + std::string("\r\n") + piece + "\r\n";
  }
  chunked += "0\r\n\r\n";
  const RawReply reply =
      RawExchange(daemon_->port(),
                  "POST /v1/sessions/" + scratch +
                      "/poses HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/x-ndjson\r\n"
                      "Transfer-Encoding: chunked\r\n\r\n" +
                      chunked);
  EXPECT_TRUE(reply.closed);
  ExpectRefused(reply, 413, "limit of");
  // What the problem says was stored is what is stored: the lines of the first chunk.
  EXPECT_EQ(Member(reply.doc, "accepted", -1), 5) << reply.body;
  EXPECT_EQ(daemon_->AllPairs(scratch).size(), 5u);
}

// --- Deep nesting --------------------------------------------------------------------------------

TEST_F(DaemonHostileTest, DeeplyNestedBodiesAre400WithThePosition) {
  const std::string arrays = Nested(kNesting, false);
  const std::string objects = Nested(kNesting, true);
  struct Case {
    std::string method, path, body;
  };
  const std::vector<Case> cases = {
      {"POST", "/v1/sessions", arrays},
      {"POST", "/v1/sessions", objects},
      {"POST", "/v1/sessions", R"({"configuration": "eye_in_hand", "name": )" + arrays + "}"},
      {"POST", Ref("/poses"), arrays},
      {"POST", Ref("/poses"), objects},
      {"POST", Ref("/poses"), PairText(arrays)},
      {"POST", Ref("/poses"), R"({"pairs": )" + arrays + "}"},
      {"POST", Ref("/solve"), objects},  // a copy of this body once overflowed the stack
      {"PATCH", Ref("/poses/0"), arrays},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.method + " " + c.path + " " + c.body.substr(0, 60));
    ExpectRefused(daemon_->Send(c.method, c.path, c.body, "application/json"), 400,
                  "nested deeper than 64 levels");
  }
  // The bound itself: 64 levels parse (and are then refused for their shape), 65 do not.
  ExpectRefused(daemon_->Send("POST", "/v1/sessions", Nested(64, false), "application/json"), 422,
                "must be an object");
  ExpectRefused(daemon_->Send("POST", "/v1/sessions", Nested(65, false), "application/json"), 400,
                "invalid JSON at byte 65: nested deeper than 64 levels");
}

TEST_F(DaemonHostileTest, DeeplyNestedNdjsonLineIsRejectedWithTheReason) {
  const std::string body = PairText(Nested(kNesting, false)) + "\n" + Nested(kNesting, true) + "\n";
  const HttpReply reply = daemon_->Send("POST", Ref("/poses"), body, "application/x-ndjson");
  ASSERT_EQ(reply.status, 422) << reply.body.substr(0, 300);
  EXPECT_TRUE(IsValidUtf8(reply.body));
  EXPECT_EQ(reply.doc["rejected"], 2);
  for (const json& line : reply.doc["lines"]) {
    EXPECT_NE(line["errors"][0]["message"].get<std::string>().find("nested deeper than 64"),
              std::string::npos)
        << line;
  }
  ExpectUnharmed();
}

// --- Bytes that are not UTF-8 --------------------------------------------------------------------

TEST_F(DaemonHostileTest, InvalidUtf8InJsonStringsIs400Escaped) {
  struct Case {
    std::string path, body, escaped;
  };
  const std::vector<Case> cases = {
      {"/v1/sessions", "{\"configuration\": \"eye_in_hand\", \"name\": \"\xFF\xFE\"}", "\\xFF"},
      {"/v1/sessions", "{\"configuration\": \"eye_in_hand\", \"name\": \"ok \xC0\xAF\"}", "\\xC0"},
      {"/v1/sessions", "{\"configuration\": \"eye_in_hand\", \"name\": \"\xED\xA0\x80\"}", "\\xED"},
      {Ref("/poses"), PairText("[0, 0, 0]").insert(1, "\"id\": \"stop-\xFF\", "), "\\xFF"},
      {Ref("/poses"), "{\"\xF5\x80\x80\x80\": 1}", "\\xF5"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.path + " " + c.body);
    const HttpReply reply = daemon_->Send("POST", c.path, c.body, "application/json");
    ExpectRefused(reply, 400, "invalid JSON at byte ");
    EXPECT_NE(Member(reply.doc, "detail", std::string()).find(c.escaped), std::string::npos)
        << reply.body;
  }
  // An escaped lone surrogate is no character either.
  ExpectRefused(
      daemon_->Send("POST", "/v1/sessions", R"({"configuration": "eye_in_hand", "name": "\ud800"})",
                    "application/json"),
      400, "surrogate");
}

TEST_F(DaemonHostileTest, InvalidUtf8InPathQueryAndHeadersIsEscaped) {
  ExpectRefused(daemon_->Get("/v1/sessions/%FF%FE"), 404, "no route for /v1/sessions/\\xFF\\xFE");
  ExpectRefused(
      daemon_->Send("POST", "/v1/sessions/%FF%FE/poses", PairText("[0, 0, 0]"), "application/json"),
      404, "no route for /v1/sessions/\\xFF\\xFE/poses");
  ExpectRefused(daemon_->Get("/v1/sessions?cursor=%FF"), 400, "malformed cursor '\\xFF'");
  ExpectRefused(daemon_->Get(Ref("/poses?cursor=%FF%80")), 400, "malformed cursor '\\xFF\\x80'");
  ExpectRefused(daemon_->Get(Ref("/solves?limit=%C3")), 400, "got '\\xC3'");
  ExpectRefused(daemon_->Send("POST", "/v1/sessions", "{}", "application/\xFF\xFEjson"), 415,
                "(got application/\\xFF\\xFEjson)");
  // Header values nobody echoes are simply ignored.
  EXPECT_EQ(daemon_->Get(Ref(), {{"X-Client", "\xFF\xFE"}, {"If-None-Match", "\"\xC0\""}}).status,
            200);
  ExpectUnharmed();
}

// --- Numbers -------------------------------------------------------------------------------------

TEST_F(DaemonHostileTest, NonFiniteNumbersAre400WithTheReasonAndPosition) {
  struct Literal {
    std::string text, reason;
  };
  const std::vector<Literal> literals = {{"NaN", "invalid literal"},
                                         {"Infinity", "invalid literal"},
                                         {"-Infinity", "invalid number"},
                                         {"1e400", "number out of range: '1e400'"},
                                         {"-1e400", "number out of range: '-1e400'"}};
  for (const Literal& literal : literals) {
    // The same wording on every route that reads a JSON body.
    const std::vector<std::pair<std::string, std::string>> targets = {{"POST", Ref("/poses")},
                                                                      {"POST", "/v1/sessions"},
                                                                      {"POST", Ref("/solve")},
                                                                      {"PATCH", Ref("/poses/0")}};
    for (const auto& [method, path] : targets) {
      SCOPED_TRACE(method + " " + path + " " + literal.text);
      const std::string body =
          path == Ref("/poses")
              ? PairText("[" + literal.text + ", 0, 0]")
              : R"({"configuration": "eye_in_hand", "name": )" + literal.text + "}";
      const HttpReply reply = daemon_->Send(method, path, body, "application/json");
      ExpectRefused(reply, 400, literal.reason);
      // "invalid JSON at byte B", B within the offending literal.
      const std::string detail = Member(reply.doc, "detail", std::string());
      ASSERT_EQ(detail.rfind("invalid JSON at byte ", 0), 0u) << detail;
      const std::size_t byte = std::stoul(detail.substr(21));
      const std::size_t start = body.find(literal.text);
      EXPECT_GT(byte, start) << detail;
      EXPECT_LE(byte, start + literal.text.size()) << detail;
    }
  }
}

TEST_F(DaemonHostileTest, AbsurdTranslationsAre422AtTheComponent) {
  const std::string camera =
      R"("camera": {"translation": [0, 0, 0.5], "rotation_vector": [0, 0, 0]})";
  struct Case {
    std::string robot, path, message;
  };
  const std::vector<Case> cases = {
      {R"({"translation": [1e308, 0, 0], "rotation_vector": [0, 0, 0]})", "/robot/translation/0",
       "beyond the 10000 m"},
      {R"({"translation": [0, -1e200, 0], "quaternion_wxyz": [1, 0, 0, 0]})",
       "/robot/translation/1", "beyond"},
      {R"({"translation": [0, 0, 2e7], "rotation_vector": [0, 0, 0], "length_unit": "mm"})",
       "/robot/translation/2", "translation 20000 m is beyond"},
      {R"({"matrix": [[1, 0, 0, 1e200], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})",
       "/robot/matrix/0/3", "beyond"},
      {R"({"format": "kuka", "values": [0, 3e7, 0, 0, 0, 0]})", "/robot/values/1", "beyond"},
      {R"({"format": "ur", "values": [0, 0, 1e5, 0, 0, 0]})", "/robot/values/2", "beyond"},
      // Rotations with huge entries are not rotations.
      {R"({"matrix": [[1e200, 0, 0, 0], [0, 1e200, 0, 0], [0, 0, 1e200, 0], [0, 0, 0, 1]]})",
       "/robot/matrix", "not orthonormal"},
      {R"({"matrix": [[1e200, -1e200, 0, 0], [1e200, 1e200, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})",
       "/robot/matrix", "not orthonormal"},
      {R"({"matrix": [[1e154, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})",
       "/robot/matrix", "not orthonormal"},
      // Angles beyond ±1e4° are garbage (or a unit mix-up), like translations beyond 1e4 m.
      {R"({"translation": [0, 0, 0], "rotation_vector": [1e308, 1e308, 1e308]})",
       "/robot/rotation_vector/0", "beyond ±10000°"},
      {R"({"format": "ur", "values": [0, 0, 0, 1e308, 1e308, 0]})", "/robot/values/3",
       "beyond ±10000°"},
      {R"({"translation": [0, 0, 0], "quaternion_wxyz": [1e308, 1e308, 0, 0]})",
       "/robot/quaternion_wxyz", "not unit length"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.robot);
    const HttpReply reply = daemon_->Send(
        "POST", Ref("/poses"), "{\"robot\": " + c.robot + ", " + camera + "}", "application/json");
    ExpectRefused(reply, 422, c.path);
    EXPECT_EQ(ErrorPath(reply), c.path) << reply.body;
    EXPECT_NE(reply.body.find(c.message), std::string::npos) << reply.body;
  }
  // Within reach is fine: a 9 km gantry, and the same in millimetres.
  const std::string scratch = Scratch();
  EXPECT_EQ(daemon_
                ->Send("POST", "/v1/sessions/" + scratch + "/poses", PairText("[9000, 0, 0]"),
                       "application/json")
                .status,
            201);
  EXPECT_EQ(daemon_
                ->Send("POST", "/v1/sessions/" + scratch + "/poses",
                       R"({"robot": {"translation": [0, 9e6, 0], "rotation_vector": [0, 0, 0],)"
                       R"( "length_unit": "mm"}, )" +
                           camera + "}",
                       "application/json")
                .status,
            201);
}

// --- Huge arrays ---------------------------------------------------------------------------------

TEST_F(DaemonHostileTest, HugeArraysAre422NamingTheField) {
  const std::string translation = "[" + Repeated("0", 400000, ",") + "]";
  HttpReply reply = daemon_->Send("POST", Ref("/poses"), PairText(translation), "application/json");
  ExpectRefused(reply, 422, "/robot/translation: expected 3 numbers, got 400000");

  const std::string row = "[" + Repeated("0", 1000, ",") + "]";
  const std::string matrix = "[" + Repeated(row, 1000, ",") + "]";
  reply = daemon_->Send("POST", Ref("/poses"),
                        R"({"robot": {"matrix": )" + matrix + R"(}, "camera": {"matrix": [[]]}})",
                        "application/json");
  ExpectRefused(reply, 422, "/robot/matrix: expected 4 rows, got 1000");

  reply = daemon_->Send("POST", Ref("/poses"), R"({"pairs": [)" + Repeated(row, 1000, ",") + "]}",
                        "application/json");
  ExpectRefused(reply, 422, "1000 invalid pairs; the first 100 are listed");
}

TEST_F(DaemonHostileTest, BatchWithinTheLimitIsStoredWholeOrRefusedWhole) {
  // There is no batch maximum beyond the body limit: what fits is one transaction.
  const std::string scratch = Scratch();
  Rng rng(5);
  RunScenario scenario;
  scenario.stops = 2000;
  const SimulatedRun run = SimulateRun(scenario, rng);
  json pairs = json::array();
  for (const PosePair& pair : run.pairs) pairs.push_back(PairJson(pair, PoseForm::kMatrix));
  pairs.push_back(pairs[0]);
  pairs.back()["robot"]["matrix"][3][3] = 2.0;  // the last pair is invalid: nothing is stored
  HttpReply reply = daemon_->Post("/v1/sessions/" + scratch + "/poses", {{"pairs", pairs}});
  ExpectRefused(reply, 422, "/pairs/2000/robot/matrix/3/3");
  EXPECT_TRUE(daemon_->AllPairs(scratch).empty());
  pairs.erase(pairs.end() - 1);
  ASSERT_LT((json{{"pairs", pairs}}.dump().size()), kBodyLimit);
  reply = daemon_->Post("/v1/sessions/" + scratch + "/poses", {{"pairs", pairs}});
  ASSERT_EQ(reply.status, 201) << reply.body.substr(0, 300);
  EXPECT_EQ(reply.doc["accepted"], 2000);
  EXPECT_EQ(daemon_->AllPairs(scratch).size(), 2000u);
}

TEST_F(DaemonHostileTest, ManyTinyInvalidItemsGetASmallAnswer) {
  // 300,000 invalid pairs, or 200,000 invalid NDJSON lines: counted, the first 100 listed (listing
  // every one answered 8 MiB bodies with 380 MB, built in gigabytes of memory).
  HttpReply reply =
      daemon_->Send("POST", Ref("/poses"), R"({"pairs": [)" + Repeated("1", 300000, ",") + "]}",
                    "application/json");
  ExpectRefused(reply, 422, "300000 invalid pairs; the first 100 are listed");
  EXPECT_EQ(reply.doc["errors"].size(), 100u);
  EXPECT_LT(reply.body.size(), 20000u);

  reply = daemon_->Send("POST", Ref("/poses"), Repeated("x", 200000, "\n"), "application/x-ndjson");
  ASSERT_EQ(reply.status, 422) << reply.body.substr(0, 300);
  EXPECT_EQ(reply.doc["rejected"], 200000);
  EXPECT_EQ(reply.doc["lines"].size(), 100u);
  EXPECT_EQ(reply.doc["rejected_unlisted"], 199900);
  EXPECT_LT(reply.body.size(), 30000u);
  EXPECT_NE(reply.doc["lines"][0]["errors"][0]["message"].get<std::string>().find(
                "invalid JSON at byte 1"),
            std::string::npos)
      << reply.doc["lines"][0];
  ExpectUnharmed();
}

// --- Path traversal in ids -----------------------------------------------------------------------

TEST_F(DaemonHostileTest, PathTraversalAndOddIdsAre404) {
  const std::vector<std::string> paths = {
      "/v1/sessions/..%2F..%2Fetc%2Fpasswd",
      "/v1/sessions/..%2F..%2Fetc%2Fpasswd/poses",
      "/v1/sessions/%2e%2e/poses",
      "/v1/sessions/%2e%2e",
      "/v1/sessions/../../etc/passwd",
      "/v1/sessions/x%00y",
      "/v1/sessions/" + reference_ + "%00/poses",
      "/v1/sessions/" + reference_ + "%2F..%2F..%2Fhandeye.db",
      "/ui/..%2F..%2Fetc%2Fpasswd",
      "/ui/%2e%2e%2fhandeye.db",
      "/v1/sessions/" + std::string(65, 'a'),
      "/v1/sessions/" + std::string(5000, 'a') + "/calibration",
  };
  for (const std::string& path : paths) {
    SCOPED_TRACE(path.substr(0, 80));
    for (const char* method : {"GET", "POST", "DELETE"}) {
      const bool post = std::string(method) == "POST";
      const HttpReply reply = daemon_->Send(method, path, post ? PairText("[0, 0, 0]") : "",
                                            post ? "application/json" : "");
      EXPECT_EQ(reply.body.find("root:"), std::string::npos);
      ExpectRefused(reply, 404, "no route for /");
    }
  }
  // 10,000 characters are beyond cpp-httplib's request-line limit (8 KiB).
  ExpectRefused(daemon_->Get("/v1/sessions/" + std::string(10000, 'a')), 414,
                "the request line is longer than 8192 bytes");
  EXPECT_EQ(DaemonFiles(), files_) << "a file appeared in or vanished from the daemon's directory";
}

// --- SQL fragments -------------------------------------------------------------------------------

TEST_F(DaemonHostileTest, SqlFragmentsInNamesAreStoredByteForByte) {
  for (const std::string& name : {std::string("x'); DROP TABLE sessions;--"),
                                  std::string("\" OR \"\"=\"; DELETE FROM pairs; --"),
                                  std::string("a\0b'--", 6), std::string("%_\\'\\\"")}) {
    SCOPED_TRACE(name);
    const HttpReply created =
        daemon_->Post("/v1/sessions", {{"name", name}, {"configuration", "eye_in_hand"}});
    ASSERT_EQ(created.status, 201) << created.body;  // names are free text
    EXPECT_EQ(created.doc["name"].get<std::string>(), name);
    const HttpReply got = daemon_->Get(created.Header("Location"));
    ASSERT_EQ(got.status, 200);
    EXPECT_EQ(got.doc["name"].get<std::string>(), name);
    ExpectUnharmed();
  }
  const HttpReply list = daemon_->Get("/v1/sessions?limit=1000");
  bool listed = false;
  for (const json& session : list.doc["sessions"]) listed = listed || session["id"] == reference_;
  EXPECT_TRUE(listed) << "the other sessions are still there";
}

TEST_F(DaemonHostileTest, SqlFragmentsInPathsAndQueriesAre4xx) {
  struct Case {
    std::string path;
    int status;
    std::string detail;
  };
  const std::vector<Case> cases = {
      {"/v1/sessions/x'%3B%20DROP%20TABLE%20sessions%3B--", 404, "no route for"},
      {"/v1/sessions/'%20OR%20'1'%3D'1/poses", 404, "no route for"},
      {"/v1/sessions/1%20OR%201%3D1", 404, "no route for"},
      {"/v1/sessions/x--", 404, "no session 'x--'"},
      {"/v1/sessions?cursor=1%3BDROP%20TABLE%20pairs", 400,
       "malformed cursor '1;DROP TABLE pairs'"},
      {"/v1/sessions?cursor='%20OR%201%3D1%20--", 400, "malformed cursor"},
      {"/v1/sessions?cursor=-1", 400, "malformed cursor"},
      {"/v1/sessions?cursor=99999999999999999999", 400, "malformed cursor"},
      {Ref("/poses?cursor=0%20OR%201%3D1"), 400, "malformed cursor"},
      {Ref("/solves?cursor=1)%20UNION%20SELECT%20*%20FROM%20sessions--"), 400, "malformed cursor"},
      {"/v1/sessions?limit=1;DROP", 400, "limit must be an integer from 1 to 1000"},
      {Ref("/poses?limit=1%20OR%201%3D1"), 400, "limit must be"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.path);
    ExpectRefused(daemon_->Get(c.path), c.status, c.detail);
  }
}

TEST_F(DaemonHostileTest, SqlFragmentsAsPairIdsAreStoredVerbatimAndDeduplicatedExactly) {
  const std::string scratch = Scratch();
  const std::string poses = "/v1/sessions/" + scratch + "/poses";
  const std::vector<std::string> ids = {
      "' OR 1=1 --",          "' OR 1=1 -- ",        "%", "_", "' OR '1'='1",
      std::string("a\0b", 3), std::string("a\0c", 3)};
  auto post = [&](const std::string& id) {
    json pair = json::parse(PairText("[0, 0, 0]"));
    pair["id"] = id;
    return daemon_->Post(poses, pair);
  };
  for (const std::string& id : ids) {
    SCOPED_TRACE(id);
    const HttpReply first = post(id);
    ASSERT_EQ(first.status, 201) << first.body;
    EXPECT_EQ(first.doc["accepted"], 1);  // no other id matches, however it is spelled
    const HttpReply again = post(id);
    ASSERT_EQ(again.status, 201) << again.body;
    EXPECT_EQ(again.doc["duplicates"], 1);
    EXPECT_EQ(again.doc["accepted"], 0);
  }
  const std::vector<json> stored = daemon_->AllPairs(scratch);
  ASSERT_EQ(stored.size(), ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k)
    EXPECT_EQ(stored[k]["id"].get<std::string>(), ids[k]);
  ExpectUnharmed();
}

// --- HTTP/1.1 framing and request smuggling ------------------------------------------------------

TEST_F(DaemonHostileTest, AmbiguousFramingIsRefusedBeforeTheBodyIsRead) {
  const std::string create = R"({"name": "smuggled", "configuration": "eye_in_hand"})";
  const std::string smuggled =
      "POST /v1/sessions HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\n"
      "Content-Length: " +
      std::to_string(create.size()) + "\r\n\r\n" + create;
  struct Case {
    std::string name, request;
    int status;
    std::string detail;
  };
  const std::string post = "POST " + Ref("/poses") +
                           " HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\n";
  const std::vector<Case> cases = {
      {"length and chunked",
       post +
           "Content-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n"
           "0\r\n\r\n" +
           smuggled,
       400, "Transfer-Encoding and Content-Length together"},
      {"chunked and length",
       post +
           "Transfer-Encoding: chunked\r\nContent-Length: 200\r\n\r\n"
           "0\r\n\r\n" +
           smuggled,
       400, "ambiguous"},
      {"two lengths",
       post + "Content-Length: 0\r\nContent-Length: " + std::to_string(smuggled.size()) +
           "\r\n\r\n" + smuggled,
       400, "Content-Length must be one decimal number"},
      {"length list", post + "Content-Length: 2, 2\r\n\r\n{}", 400, "got '2, 2'"},
      {"signed length", post + "Content-Length: +2\r\n\r\n{}", 400, "got '+2'"},
      {"negative length", post + "Content-Length: -1\r\n\r\n" + smuggled, 400, "got '-1'"},
      {"hex length", post + "Content-Length: 0x10\r\n\r\n" + smuggled, 400, "got '0x10'"},
      {"other coding", post + "Transfer-Encoding: gzip, chunked\r\n\r\n0\r\n\r\n" + smuggled, 501,
       "Transfer-Encoding 'gzip, chunked' is not supported"},
      {"coding twice",
       post +
           "Transfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n\r\n"
           "0\r\n\r\n" +
           smuggled,
       501, "not supported"},
      {"bad chunk size",
       post + "Transfer-Encoding: chunked\r\n\r\nzz\r\n{}\r\n0\r\n\r\n" + smuggled, 400,
       "chunked framing is malformed"},
      {"chunk size overflow",
       post + "Transfer-Encoding: chunked\r\n\r\nffffffffffffffffffff\r\n{}\r\n0\r\n\r\n" +
           smuggled,
       400, "chunked framing is malformed"},
      {"bad chunk size, plain route",
       "PATCH " + Ref("/poses/0") +
           " HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\n"
           "Transfer-Encoding: chunked\r\n\r\nxyz\r\n{}\r\n0\r\n\r\n" +
           smuggled,
       400, "chunked framing is malformed"},
      {"10,000 headers",
       "GET " + Ref() + " HTTP/1.1\r\nHost: localhost\r\n" +
           Repeated("X-Filler: 1", 10000, "\r\n") + "\r\n\r\n",
       431, "at most 100 are accepted"},
      // Refused requests whose body carries another request: the body is never parsed as one.
      {"405 with a body",
       "PUT /v1/sessions HTTP/1.1\r\nHost: localhost\r\nContent-Length: " +
           std::to_string(smuggled.size()) + "\r\n\r\n" + smuggled,
       405, "PUT is not allowed on /v1/sessions"},
      {"404 with a body",
       "POST /v1/nothing HTTP/1.1\r\nHost: localhost\r\nContent-Length: " +
           std::to_string(smuggled.size()) + "\r\n\r\n" + smuggled,
       404, "no route for /v1/nothing"},
      {"GET with a body",
       "GET " + Ref() + " HTTP/1.1\r\nHost: localhost\r\nContent-Length: " +
           std::to_string(smuggled.size()) + "\r\n\r\n" + smuggled,
       400, "takes no body"},
      {"404 with a chunked body",
       "POST /v1/nothing HTTP/1.1\r\nHost: localhost\r\n"
       "Transfer-Encoding: chunked\r\n\r\n5\r\nhello\r\n0\r\n\r\n" +
           smuggled,
       404, "no route for"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const RawReply reply = RawExchange(daemon_->port(), c.request);
    EXPECT_TRUE(reply.closed) << "the connection must close after a framing error";
    ExpectRefused(reply, c.status, c.detail);
  }
  // A smuggled request aligned with the 4 KiB receive buffer is not executed either.
  const std::string head = "PUT /v1/sessions HTTP/1.1\r\nHost: localhost\r\nContent-Length: ";
  const std::string padding(4096 - head.size() - 8, 'p');
  const std::string body = padding + smuggled;
  const RawReply aligned =
      RawExchange(daemon_->port(), head + std::to_string(body.size()) + "\r\n\r\n" + body);
  ExpectRefused(aligned, 405, "not allowed");
  const HttpReply sessions = daemon_->Get("/v1/sessions?limit=1000");
  ASSERT_EQ(sessions.status, 200);
  for (const json& session : sessions.doc["sessions"]) {
    EXPECT_NE(session["name"], "smuggled") << "a request hidden in a refused body was executed";
  }
}

TEST_F(DaemonHostileTest, OversizedRequestLineAndHeaderLineAre4xx) {
  // cpp-httplib's limits (8 KiB each); the rest of the request is never taken for another one.
  RawReply reply = RawExchange(
      daemon_->port(), "GET /v1/sessions?name=" + std::string(std::size_t{100} * 1024, 'q') +
                           " HTTP/1.1\r\nHost: localhost\r\n\r\n" + "GET " + Ref() +
                           " HTTP/1.1\r\nHost: localhost\r\n\r\n");
  EXPECT_TRUE(reply.closed);
  ExpectRefused(reply, 414, "the request line is longer than 8192 bytes");
  reply = RawExchange(daemon_->port(), "GET " + Ref() + " HTTP/1.1\r\nHost: localhost\r\nX-Long: " +
                                           std::string(10000, 'h') + "\r\nX-After: 1\r\n\r\n");
  EXPECT_TRUE(reply.closed);
  ExpectRefused(reply, 400, "a header line is longer than 8192 bytes");
}

TEST_F(DaemonHostileTest, BodyWithoutALengthIsEmptyNotAWait) {
  // RFC 9112: no Content-Length and no chunked coding means no body. cpp-httplib used to wait for
  // the connection to close (the read timeout, 10 s) before answering.
  for (const std::string& path : {std::string("/v1/sessions"), Ref("/poses"), Ref("/poses/0")}) {
    SCOPED_TRACE(path);
    const std::string method = path == Ref("/poses/0") ? "PATCH" : "POST";
    const RawReply reply =
        RawExchange(daemon_->port(),
                    method + " " + path +
                        " HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\n\r\n",
                    /*until_close=*/false);
    EXPECT_LT(reply.elapsed, 1s);
    EXPECT_EQ(reply.responses, 1);
    EXPECT_EQ(reply.status, 400) << reply.body;
    ExpectCleanProblemBody(reply.body, "invalid JSON at byte 1");
    ExpectUnharmed();
  }
}

TEST(DaemonHostileLogTest, JsonLogLinesStayJsonWhateverThePathHolds) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start({"--log-format", "json"}));
  // A quote, a backslash, invalid UTF-8 and a tab, all of which the access line repeats.
  const RawReply reply = RawExchange(
      daemon.port(), "GET /v1/sessions/a%22b%5Cc%FF%09d HTTP/1.1\r\nHost: localhost\r\n\r\n",
      /*until_close=*/false);
  EXPECT_EQ(reply.status, 404) << reply.body;
  ASSERT_EQ(daemon.Stop(SIGTERM), 0);
  std::istringstream log(daemon.Log());
  int lines = 0;
  bool access_line_seen = false;
  for (std::string line; std::getline(log, line); ++lines) {
    const json entry = json::parse(line, nullptr, false);
    ASSERT_TRUE(entry.is_object() && entry["message"].is_string()) << "not JSON: " << line;
    if (entry["message"].get<std::string>().find("/v1/sessions/a") != std::string::npos) {
      access_line_seen = true;
    }
  }
  EXPECT_GT(lines, 2);
  EXPECT_TRUE(access_line_seen) << daemon.Log();
}

}  // namespace
}  // namespace handeye::testing
