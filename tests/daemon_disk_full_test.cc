// handeyed on a full disk: its database on a small tmpfs made by the test (skipped, with the
// reason, where mounting is not allowed). Filling the file system gives 507 problem+json, never
// 500; every pair acknowledged before is still there, reads keep working, the daemon restarts on
// the full disk, and once space is freed it stores again without a restart.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <set>

#include "daemon_fixture.h"
#include "solver/simulation.h"

namespace handeye::testing {
namespace {

constexpr const char* kFileSystemSize = "size=3m";

// A tmpfs mounted over `dir` for the life of the object (root with CAP_SYS_ADMIN only).
class TmpfsMount {
 public:
  explicit TmpfsMount(std::string dir) : dir_(std::move(dir)) {
    if (mount("tmpfs", dir_.c_str(), "tmpfs", 0, kFileSystemSize) == 0) {
      mounted_ = true;
    } else {
      error_ = std::strerror(errno);
    }
  }
  ~TmpfsMount() {
    if (mounted_) umount2(dir_.c_str(), MNT_DETACH);
  }
  TmpfsMount(const TmpfsMount&) = delete;
  TmpfsMount& operator=(const TmpfsMount&) = delete;

  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }

 private:
  std::string dir_;
  bool mounted_ = false;
  std::string error_;
};

// Writes zeros to `path` until the file system refuses; returns the bytes written.
std::size_t FillWithBallast(const std::string& path) {
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return 0;
  const std::string block(4096, '\0');
  std::size_t written = 0;
  for (;;) {
    const ssize_t n = write(fd, block.data(), block.size());
    if (n <= 0) break;
    written += static_cast<std::size_t>(n);
  }
  close(fd);
  return written;
}

std::string Path(const std::string& id, const std::string& rest = "") {
  return "/v1/sessions/" + id + rest;
}

// A batch of `count` pairs with ids prefix-0 .. prefix-(count-1), cycling through `run`.
json Batch(const SimulatedRun& run, int count, const std::string& prefix) {
  json pairs = json::array();
  for (int k = 0; k < count; ++k) {
    pairs.push_back(PairJson(run.pairs[static_cast<std::size_t>(k) % run.pairs.size()],
                             PoseForm::kMatrix, prefix + "-" + std::to_string(k)));
  }
  return {{"pairs", pairs}};
}

std::set<std::string> StoredIds(const Daemon& daemon, const std::string& id) {
  std::set<std::string> ids;
  for (const json& pair : daemon.AllPairs(id)) ids.insert(pair["id"].get<std::string>());
  return ids;
}

TEST(DaemonDiskFullTest, FullFileSystemGives507AndLosesNothing) {
  Daemon daemon;
  TmpfsMount tmpfs(daemon.dir());
  if (!tmpfs.mounted()) {
    GTEST_SKIP() << "cannot mount a tmpfs over " << daemon.dir() << " (" << tmpfs.error()
                 << "): the full-disk test needs root with CAP_SYS_ADMIN";
  }
  ASSERT_TRUE(daemon.Start({"--log-level", "warn"}));
  Rng rng(7);
  const SimulatedRun run = SimulateRun(RealisticCellScenario(Configuration::kEyeToHand, 20), rng);
  const std::string id = daemon.CreateSession({{"configuration", "eye_to_hand"}});
  ASSERT_EQ(daemon.Post(Path(id, "/poses"), Batch(run, 20, "before")).status, 201);
  ASSERT_EQ(daemon.WaitForCalibration(id, 20).status, 200);

  std::set<std::string> acknowledged = StoredIds(daemon, id);
  ASSERT_EQ(acknowledged.size(), 20u);
  const std::size_t ballast = FillWithBallast(daemon.dir() + "/ballast");
  ASSERT_GT(ballast, 0u);

  // Room is left in SQLite's free pages and WAL: keep adding until the file system says no.
  HttpReply refused;
  int batches = 0;
  for (; batches < 200; ++batches) {
    const std::string prefix = "b" + std::to_string(batches);
    refused = daemon.Post(Path(id, "/poses"), Batch(run, 50, prefix));
    if (refused.status != 201) break;
    for (int k = 0; k < 50; ++k) acknowledged.insert(prefix + "-" + std::to_string(k));
  }
  ASSERT_TRUE(refused.IsProblem(507)) << "after " << batches << " batches";
  EXPECT_NE(refused.doc["detail"].get<std::string>().find("full"), std::string::npos)
      << refused.body;
  std::printf("figure: full disk: 507 after %d more batches of 50 pairs (ballast %zu KiB)\n",
              batches, ballast / 1024);

  // Still full: still 507 for a write, reads and health answer, nothing is lost.
  EXPECT_TRUE(daemon.Post(Path(id, "/poses"), Batch(run, 50, "again")).IsProblem(507));
  EXPECT_TRUE(daemon.Post("/v1/sessions", json{{"configuration", "eye_in_hand"}}).IsProblem(507));
  EXPECT_EQ(daemon.Get("/healthz").status, 200);
  EXPECT_EQ(daemon.Get(Path(id)).status, 200);
  EXPECT_EQ(daemon.Get(Path(id, "/calibration")).status, 200);
  EXPECT_EQ(StoredIds(daemon, id), acknowledged);

  // A restart on the full disk keeps everything.
  ASSERT_EQ(daemon.Stop(SIGKILL), 128 + SIGKILL);
  ASSERT_TRUE(daemon.Start({"--log-level", "warn"})) << daemon.Log();
  EXPECT_EQ(StoredIds(daemon, id), acknowledged);
  EXPECT_EQ(daemon.Get(Path(id)).doc["pose_count"], acknowledged.size());

  // Space back: stored again, without a restart.
  ASSERT_EQ(unlink((daemon.dir() + "/ballast").c_str()), 0);
  const HttpReply stored = daemon.Post(Path(id, "/poses"), Batch(run, 50, "after"));
  ASSERT_EQ(stored.status, 201) << stored.body;
  for (int k = 0; k < 50; ++k) acknowledged.insert("after-" + std::to_string(k));
  EXPECT_EQ(StoredIds(daemon, id), acknowledged);
  const HttpReply calibration =
      daemon.WaitForCalibration(id, static_cast<int>(acknowledged.size()));
  EXPECT_EQ(calibration.status, 200) << calibration.body;
  EXPECT_EQ(daemon.Stop(SIGTERM), 0) << daemon.Log();
}

}  // namespace
}  // namespace handeye::testing
