// The API's problem table (server/problems.h): every problem has a status, a type slug and a
// title; the store's, the solver's and a solve's outcomes map to the problems the API has always
// answered for them; the writers put the table's row in the document.
#include "server/problems.h"

#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "server/http_util.h"

namespace handeye::server {
namespace {

using nlohmann::json;
using storage::SessionState;
using storage::StorageError;

// What a client sees of a problem: status and slug (title where it matters).
struct Expected {
  int status;
  std::string slug;
};

void ExpectType(Problem problem, const Expected& expected, const std::string& what) {
  EXPECT_EQ(TypeOf(problem).status, expected.status) << what;
  EXPECT_EQ(TypeOf(problem).slug, expected.slug) << what;
}

json Document(const httplib::Response& res) {
  EXPECT_EQ(res.get_header_value("Content-Type"), kProblemJson);
  return json::parse(res.body);
}

TEST(ProblemTable, EveryProblemHasAnErrorStatusASlugAndATitle) {
  ASSERT_FALSE(AllProblems().empty());
  for (const Problem problem : AllProblems()) {
    const ProblemType& type = TypeOf(problem);
    const std::string where = "problem " + std::to_string(static_cast<int>(problem));
    EXPECT_GE(type.status, 400) << where;
    EXPECT_LE(type.status, 599) << where;
    ASSERT_NE(type.slug, nullptr) << where;
    ASSERT_NE(type.title, nullptr) << where;
    const std::string slug = type.slug;
    EXPECT_FALSE(slug.empty()) << where;
    for (const char c : slug) {
      EXPECT_TRUE(std::islower(static_cast<unsigned char>(c)) || c == '-') << where << ": " << slug;
    }
    EXPECT_FALSE(std::string(type.title).empty()) << where;
  }
}

TEST(ProblemTable, NoTwoProblemsAnswerTheSame) {
  std::set<std::tuple<int, std::string, std::string>> seen;
  for (const Problem problem : AllProblems()) {
    const ProblemType& type = TypeOf(problem);
    EXPECT_TRUE(seen.emplace(type.status, type.slug, type.title).second)
        << type.slug << " / " << type.title;
  }
}

// Clients match on the slug: the OpenAPI document's Problem schema names every one.
TEST(ProblemTable, TheOpenApiDocumentNamesEverySlug) {
  std::ifstream in(HANDEYE_TEST_DATA_DIR "/../../api/openapi.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string document = text.str();
  ASSERT_FALSE(document.empty());
  for (const Problem problem : AllProblems()) {
    const std::string slug = TypeOf(problem).slug;
    EXPECT_NE(document.find("`" + slug + "`"), std::string::npos) << slug;
  }
}

TEST(ProblemTable, EveryStorageErrorHasItsProblem) {
  const struct {
    StorageError code;
    Expected expected;
  } kCases[] = {
      {StorageError::kOk, {500, "storage-error"}},  // never an error; answered as the catch-all
      {StorageError::kNotFound, {404, "not-found"}},
      {StorageError::kConflict, {409, "conflict"}},
      {StorageError::kDuplicate, {409, "duplicate"}},
      {StorageError::kCorrupt, {500, "storage-error"}},
      {StorageError::kReadOnly, {503, "read-only"}},
      {StorageError::kFull, {507, "storage-full"}},
      {StorageError::kIo, {503, "storage-unavailable"}},
      {StorageError::kInvalid, {400, "bad-request"}},
      {StorageError::kSessionFull, {409, "session-full"}},
  };
  for (const auto& c : kCases) {
    ExpectType(ProblemFor(c.code), c.expected, storage::StorageErrorName(c.code));
  }
}

TEST(ProblemTable, EverySolverErrorCodeHasItsProblem) {
  const struct {
    ErrorCode code;
    Expected expected;
    const char* name;
  } kCases[] = {
      {ErrorCode::kInvalidInput, {422, "invalid-input"}, "invalid input"},
      {ErrorCode::kDegenerate, {409, "not-ready"}, "degenerate"},
      {ErrorCode::kInconsistent, {409, "inconsistent"}, "inconsistent"},
      {ErrorCode::kNumerical, {500, "solve-failed"}, "numerical"},
  };
  for (const auto& c : kCases) ExpectType(ProblemFor(c.code), c.expected, c.name);
}

TEST(ProblemTable, AFailedSolveAnswersByTheStateItLeft) {
  ExpectType(ProblemForSolveState(SessionState::kDegenerate), {409, "not-ready"}, "degenerate");
  EXPECT_STREQ(TypeOf(ProblemForSolveState(SessionState::kDegenerate)).title, "No calibration yet");
  ExpectType(ProblemForSolveState(SessionState::kInconsistent), {409, "inconsistent"},
             "inconsistent");
  ExpectType(ProblemForSolveState(SessionState::kFailed), {500, "solve-failed"}, "failed");
}

TEST(WriteProblem, PutsTheTableRowInTheDocument) {
  httplib::Response res;
  WriteProblem(res, Problem::kNoSuggestions, "no stops yet");
  EXPECT_EQ(res.status, 409);
  const json doc = Document(res);
  EXPECT_EQ(doc["type"], "https://handeye.dev/problems/not-ready");
  EXPECT_EQ(doc["title"], "No suggestions yet");
  EXPECT_EQ(doc["status"], 409);
  EXPECT_EQ(doc["detail"], "no stops yet");
  EXPECT_FALSE(doc.contains("errors"));
}

TEST(WriteProblem, WithStatusKeepsTheSlugAndTitle) {
  httplib::Response res;
  WriteProblemWithStatus(res, 418, Problem::kHttpError, "teapot");
  EXPECT_EQ(res.status, 418);
  const json doc = Document(res);
  EXPECT_EQ(doc["status"], 418);
  EXPECT_EQ(doc["type"], "https://handeye.dev/problems/http-error");
}

TEST(WriteError, InvalidInputIs422NamingThePath) {
  httplib::Response res;
  WriteError(res, Error::InvalidInput("/pairs/0/robot", "expected an object"));
  EXPECT_EQ(res.status, 422);
  const json doc = Document(res);
  EXPECT_EQ(doc["type"], "https://handeye.dev/problems/invalid-input");
  EXPECT_EQ(doc["detail"], "/pairs/0/robot: expected an object");
  ASSERT_EQ(doc["errors"].size(), 1u);
  EXPECT_EQ(doc["errors"][0]["path"], "/pairs/0/robot");
}

TEST(WriteError, OtherCodesAnswerTheirProblemWithTheMessage) {
  httplib::Response res;
  WriteError(res, Error::Degenerate("all rotations are about one axis"));
  EXPECT_EQ(res.status, 409);
  EXPECT_EQ(Document(res)["detail"], "all rotations are about one axis");
  WriteError(res, Error::Numerical("the LP did not converge"));
  EXPECT_EQ(res.status, 500);
  EXPECT_EQ(Document(res)["type"], "https://handeye.dev/problems/solve-failed");
}

TEST(WriteStorageError, SaysNothingWasStoredWhenFull) {
  httplib::Response res;
  WriteStorageError(res, storage::Status::Full("database or disk is full"));
  EXPECT_EQ(res.status, 507);
  EXPECT_EQ(Document(res)["detail"],
            "the database is full; nothing of this request was stored: database or disk is full");
  WriteStorageError(res, storage::Status::SessionFull("session 'a' holds 3 pairs"));
  EXPECT_EQ(res.status, 409);
  EXPECT_EQ(Document(res)["detail"],
            "session 'a' holds 3 pairs; nothing of this request was stored");
  WriteStorageError(res, storage::Status::NotFound("no such session"));
  EXPECT_EQ(res.status, 404);
  EXPECT_EQ(Document(res)["title"], "Not found");
}

}  // namespace
}  // namespace handeye::server
