// Pairs stored per second through the store, for 1-pair and 100-pair transactions in both
// durability modes, from 1 and from 16 writer threads at once (the daemon's HTTP threads: the store
// commits concurrent writes as one group), beside a raw sqlite3 insert loop (same columns, same
// pragmas, one prepared statement, one thread) measured in the same run; and GetSession calls per
// second from 1 and 8 threads (the 304 path of GET /sessions/{id}); and the received-text codec
// alone. Every pair is a full-precision one as the plant sends it. Files live in $TMPDIR; run on
// the disk the daemon will use.
//
//   storage_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <sqlite3.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>

#include "storage/received_codec.h"
#include "storage/store.h"
#include "tests/full_precision_pair.h"

namespace handeye::storage {
namespace {

std::string FreshPath(const std::string& name) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("handeye_bench_" + std::to_string(getpid()) + "_" + name);
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
  return path.string();
}

void RemoveDatabase(const std::string& path) {
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
}

constexpr std::string_view kReceivedPair = handeye::test_data::kFullPrecisionPair;

Pose StopPose(int stop) {
  return MakePose(Eigen::AngleAxisd(0.01 * stop, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                  Eigen::Vector3d(0.001 * stop, 0.0, 0.5));
}

const char* DurabilityLabel(bool full) { return full ? "synchronous=FULL" : "synchronous=NORMAL"; }

// The store every thread of one benchmark run shares (Setup opens it, Teardown removes it).
struct Shared {
  std::string path;
  std::unique_ptr<Store> store;
  std::string session;
  std::atomic<std::int64_t> next_stop{0};
};
Shared* shared = nullptr;

// range(1): 1 = FULL, 0 = NORMAL.
void OpenShared(const benchmark::State& state) {
  shared = new Shared;
  shared->path = FreshPath("store.db");
  StoreOptions options;
  options.durability = state.range(1) == 1 ? Durability::kFull : Durability::kNormal;
  StoreResult<std::unique_ptr<Store>> store = OpenSqliteStore(shared->path, options);
  if (!store.ok()) return;  // the benchmark reports the error
  shared->store = std::move(store).value();
  shared->session = shared->store->CreateSession(SessionSpec{}).value().id;
}

void CloseShared(const benchmark::State&) {
  shared->store.reset();
  RemoveDatabase(shared->path);
  delete shared;
  shared = nullptr;
}

// range(0): pairs per transaction (per AppendPairs call); range(1): 1 = FULL, 0 = NORMAL. Every
// thread appends its own batches to the one session.
void BM_StoreAppend(benchmark::State& state) {
  if (shared->store == nullptr) {
    state.SkipWithError("cannot open the store");
    return;
  }
  const int batch_size = static_cast<int>(state.range(0));
  const bool full = state.range(1) == 1;
  const std::string received(kReceivedPair);
  std::int64_t pairs = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<NewPair> batch;
    const std::int64_t first = shared->next_stop.fetch_add(batch_size);
    for (std::int64_t stop = first; stop < first + batch_size; ++stop) {
      batch.push_back({"stop-" + std::to_string(stop), received, StopPose(static_cast<int>(stop)),
                       StopPose(static_cast<int>(stop) + 7)});
    }
    state.ResumeTiming();
    if (!shared->store->AppendPairs(shared->session, batch).ok()) {
      state.SkipWithError("append failed");
      break;
    }
    pairs += batch_size;
  }
  // Summed over the threads and divided by the wall time: pairs stored per second in all.
  state.counters["pairs/s"] =
      benchmark::Counter(static_cast<double>(pairs), benchmark::Counter::kIsRate);
  state.SetLabel(std::string("store, ") + DurabilityLabel(full));
}

// GetSession on a session with a few pairs, as the daemon's conditional GET does once a request.
void BM_GetSession(benchmark::State& state) {
  if (shared->store == nullptr) {
    state.SkipWithError("cannot open the store");
    return;
  }
  std::int64_t reads = 0;
  for (auto _ : state) {
    if (!shared->store->GetSession(shared->session).ok()) {
      state.SkipWithError("get failed");
      break;
    }
    ++reads;
  }
  state.counters["reads/s"] =
      benchmark::Counter(static_cast<double>(reads), benchmark::Counter::kIsRate);
  state.SetLabel("store");
}

// The codec alone (storage/received_codec.h), one full-precision pair a call: what schema version 6
// adds to every append (encode) and every read (decode) of a pair.
void BM_EncodeReceived(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(EncodeReceived(kReceivedPair, "bench"));
  state.counters["pairs/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(std::to_string(kReceivedPair.size()) + " bytes -> " +
                 std::to_string(EncodeReceived(kReceivedPair, "bench")->size()));
}
BENCHMARK(BM_EncodeReceived)->Unit(benchmark::kMicrosecond);

void BM_DecodeReceived(benchmark::State& state) {
  const std::string stored = EncodeReceived(kReceivedPair, "bench").value();
  for (auto _ : state) {
    benchmark::DoNotOptimize(DecodeReceived(stored.data(), stored.size(), "bench"));
  }
  state.counters["pairs/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DecodeReceived)->Unit(benchmark::kMicrosecond);

void Exec(sqlite3* db, const char* sql) { sqlite3_exec(db, sql, nullptr, nullptr, nullptr); }

// The floor: sqlite3 alone, inserting the same rows into a table of the same shape.
void BM_RawSqliteInsert(benchmark::State& state) {
  const int batch_size = static_cast<int>(state.range(0));
  const bool full = state.range(1) == 1;
  const std::string path = FreshPath("raw.db");
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  Exec(db, "PRAGMA journal_mode = WAL");
  Exec(db, full ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL");
  Exec(db, R"sql(CREATE TABLE pairs (session_seq INTEGER NOT NULL, idx INTEGER NOT NULL,
      client_id TEXT, received TEXT NOT NULL, t_base_flange BLOB NOT NULL,
      t_cam_target BLOB NOT NULL, excluded INTEGER NOT NULL DEFAULT 0,
      received_at_ms INTEGER NOT NULL, PRIMARY KEY (session_seq, idx)) WITHOUT ROWID)sql");
  sqlite3_stmt* insert = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO pairs VALUES (1, ?, ?, ?, ?, ?, 0, 0)", -1, &insert, nullptr);
  const std::string received(kReceivedPair);
  const std::string blob(128, '\x01');
  std::int64_t stop = 0;
  for (auto _ : state) {
    Exec(db, "BEGIN IMMEDIATE");
    for (int i = 0; i < batch_size; ++i, ++stop) {
      const std::string id = "stop-" + std::to_string(stop);
      sqlite3_bind_int64(insert, 1, stop);
      sqlite3_bind_text(insert, 2, id.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(insert, 3, received.c_str(), -1, SQLITE_STATIC);
      sqlite3_bind_blob(insert, 4, blob.data(), 128, SQLITE_STATIC);
      sqlite3_bind_blob(insert, 5, blob.data(), 128, SQLITE_STATIC);
      if (sqlite3_step(insert) != SQLITE_DONE) state.SkipWithError("insert failed");
      sqlite3_reset(insert);
    }
    Exec(db, "COMMIT");
  }
  state.counters["pairs/s"] =
      benchmark::Counter(static_cast<double>(stop), benchmark::Counter::kIsRate);
  state.SetLabel(std::string("raw sqlite3, ") + DurabilityLabel(full));
  sqlite3_finalize(insert);
  sqlite3_close(db);
  RemoveDatabase(path);
}

void Arguments(benchmark::internal::Benchmark* b) {
  b->ArgNames({"pairs_per_txn", "full"});
  for (int full : {1, 0}) {
    for (int batch : {1, 100}) b->Args({batch, full});
  }
  b->Unit(benchmark::kMicrosecond)->UseRealTime();
}

BENCHMARK(BM_StoreAppend)
    ->Apply(Arguments)
    ->Setup(OpenShared)
    ->Teardown(CloseShared)
    ->Threads(1)
    ->Threads(16);
BENCHMARK(BM_GetSession)
    ->ArgNames({"unused", "full"})
    ->Args({0, 1})
    ->Setup(OpenShared)
    ->Teardown(CloseShared)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime()
    ->Threads(1)
    ->Threads(8);
BENCHMARK(BM_RawSqliteInsert)->Apply(Arguments);

}  // namespace
}  // namespace handeye::storage

BENCHMARK_MAIN();
