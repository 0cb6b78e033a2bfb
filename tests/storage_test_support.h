// Fixture helpers shared by the storage tests: a fresh database per test (a SQLite file, or a
// database on the binary's PostgreSQL server: the contract suites run on both engines), sample
// sessions and pose pairs, and checks of the invariants every store must keep.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "postgres_fixture.h"
#include "solver/motions.h"
#include "storage/open_store.h"
#include "storage/store.h"

namespace handeye::storage::testing {

// A directory of its own under the test temp dir, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "handeye_storage_" + std::to_string(getpid());
    if (info != nullptr) name += std::string("_") + info->test_suite_name() + "_" + info->name();
    path_ = std::filesystem::path(::testing::TempDir()) / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// Runs `sql` on the SQLite file at `path` on a raw sqlite3 connection, outside the store (a binary
// that calls it links SQLite::SQLite3).
inline void RawSqliteExec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error);
  EXPECT_EQ(rc, SQLITE_OK) << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(db);
}

// The rows `sql` answers on the SQLite file at `path`, as psql -A -t prints them: a line per row,
// its columns joined by '|'.
inline std::string RawSqliteQuery(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  std::string rows;
  char* error = nullptr;
  const auto add_row = [](void* out, int columns, char** values, char**) {
    auto& text = *static_cast<std::string*>(out);
    for (int i = 0; i < columns; ++i) {
      if (i > 0) text += '|';
      if (values[i] != nullptr) text += values[i];
    }
    text += '\n';
    return 0;
  };
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), add_row, &rows, &error), SQLITE_OK)
      << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(db);
  return rows;
}

// The engines a contract suite runs on (INSTANTIATE_TEST_SUITE_P(..., kEngines, EngineName())).
enum class Engine { kSqlite, kPostgres };
inline const auto kEngines = ::testing::Values(Engine::kSqlite, Engine::kPostgres);
struct EngineName {
  std::string operator()(const ::testing::TestParamInfo<Engine>& info) const {
    return info.param == Engine::kSqlite ? "Sqlite" : "Postgres";
  }
};

// A fresh, empty database of one engine for one test: a file in a TempDir, or a new database on
// the binary's PostgreSQL server. `db` is what OpenStore takes; empty when the engine is absent,
// and then `skip_reason` says why.
struct TestDatabase {
  explicit TestDatabase(Engine which) : engine(which) {
    if (engine == Engine::kSqlite) {
      db = dir.File("handeye.db");
    } else if (handeye::testing::PostgresServer* server =
                   handeye::testing::PostgresServer::Shared()) {
      db = server->Database();
    } else {
      skip_reason = handeye::testing::PostgresServer::SkipReason();
    }
  }
  // Runs `sql` on the database outside the store (sqlite3, or psql): rows the store never writes.
  void RawSql(const std::string& sql) const {
    if (engine == Engine::kSqlite) {
      RawSqliteExec(db, sql);
    } else {
      handeye::testing::PostgresServer::Shared()->Psql(db, sql);
    }
  }

  // The rows `sql` answers, as psql -A -t prints them (RawSqliteQuery).
  std::string RawQuery(const std::string& sql) const {
    return engine == Engine::kSqlite ? RawSqliteQuery(db, sql)
                                     : handeye::testing::PostgresServer::Shared()->Psql(db, sql);
  }

  Engine engine;
  TempDir dir;
  std::string db;
  std::string skip_reason;
};

// Pose number `stop` of a made-up run: a rotation of 0.1 * stop rad about a tilted axis,
// translation (stop mm, 2 mm, -3 mm).
inline Pose SamplePose(int stop) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, 3.0).normalized();
  return MakePose(Eigen::AngleAxisd(0.1 * stop, axis).toRotationMatrix(),
                  Eigen::Vector3d(0.001 * stop, 0.002, -0.003));
}

inline NewPair SamplePair(int stop, std::optional<std::string> client_id = std::nullopt) {
  NewPair pair;
  pair.client_id = std::move(client_id);
  pair.received_json = R"({"robot": {"format": "ur", "values": [)" + std::to_string(stop) +
                       R"(, 0, 0, 0, 0, 0]}, "camera": {"matrix": []}})";
  pair.T_base_flange = SamplePose(stop);
  pair.T_cam_target = SamplePose(stop + 100).inverse();
  return pair;
}

inline std::vector<NewPair> SampleBatch(int first_stop, int count, const std::string& id_prefix) {
  std::vector<NewPair> batch;
  for (int i = 0; i < count; ++i) {
    batch.push_back(SamplePair(first_stop + i, id_prefix.empty()
                                                   ? std::nullopt
                                                   : std::optional(id_prefix + std::to_string(i))));
  }
  return batch;
}

inline SessionSpec SampleSpec(const std::string& name = "cell 4") {
  SessionSpec spec;
  spec.name = name;
  return spec;
}

// `db`: a SQLite path or a PostgreSQL URI (storage/open_store.h).
inline std::unique_ptr<Store> MustOpen(const std::string& db, const StoreOptions& options = {}) {
  StoreResult<std::unique_ptr<Store>> store = OpenStore(db, options);
  EXPECT_TRUE(store.ok()) << store.status().ToString();
  return store.ok() ? std::move(store).value() : nullptr;
}

// Simulated stops as pairs to append: no client id, no received text.
inline std::vector<NewPair> NewPairs(std::span<const PosePair> pairs) {
  std::vector<NewPair> out;
  for (const PosePair& pair : pairs) {
    out.push_back({std::nullopt, "{}", pair.T_base_flange, pair.T_cam_target});
  }
  return out;
}

// The pairs of a session must have indices 0..n-1 in order and as many as the session counts.
inline void ExpectDenseIndices(const std::vector<PairRecord>& pairs) {
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    ASSERT_EQ(pairs[i].index, static_cast<std::int64_t>(i));
  }
}

#define ASSERT_OK(expr)                                                        \
  do {                                                                         \
    const auto& handeye_status_ = (expr);                                      \
    ASSERT_TRUE(handeye_status_.ok()) << StatusOf(handeye_status_).ToString(); \
  } while (0)

inline Status StatusOf(const Status& status) { return status; }
template <typename T>
Status StatusOf(const StoreResult<T>& result) {
  return result.status();
}

}  // namespace handeye::storage::testing
