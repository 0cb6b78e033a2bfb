// Helper of storage_crash_test: appends batches to one session until it is killed, and after each
// acknowledged (committed) batch writes "RUN BATCH SIZE\n" to stdout with one write(2).
//
//   storage_crash_child DB SESSION_ID RUN full|normal
//
// Batch k of run r holds 1 + (7k mod 20) pairs with client ids "r<r>-b<k>-<j>/<size>" and the
// sample poses of storage_test_support.h, stops k*100 + j.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "storage_test_support.h"

int main(int argc, char** argv) {
  using namespace handeye::storage;
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s DB SESSION_ID RUN full|normal\n", argv[0]);
    return 64;
  }
  const std::string session = argv[2];
  const int run = std::atoi(argv[3]);
  StoreOptions options;
  options.durability = std::string(argv[4]) == "normal" ? Durability::kNormal : Durability::kFull;
  StoreResult<std::unique_ptr<Store>> store = OpenSqliteStore(argv[1], options);
  if (!store.ok()) {
    std::fprintf(stderr, "open: %s\n", store.status().ToString().c_str());
    return 2;
  }
  for (int batch = 0;; ++batch) {
    const int size = 1 + (7 * batch) % 20;
    const std::string prefix = "r" + std::to_string(run) + "-b" + std::to_string(batch) + "-";
    std::vector<NewPair> pairs;
    for (int j = 0; j < size; ++j) {
      pairs.push_back(handeye::storage::testing::SamplePair(
          batch * 100 + j, prefix + std::to_string(j) + "/" + std::to_string(size)));
    }
    const StoreResult<AppendOutcome> outcome = (*store)->AppendPairs(session, pairs);
    if (!outcome.ok() || outcome->accepted != size) {
      std::fprintf(stderr, "append: %s\n", outcome.status().ToString().c_str());
      return 3;
    }
    const std::string ack =
        std::to_string(run) + " " + std::to_string(batch) + " " + std::to_string(size) + "\n";
    if (write(STDOUT_FILENO, ack.data(), ack.size()) != static_cast<ssize_t>(ack.size())) return 4;
  }
}
