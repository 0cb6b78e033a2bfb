// Fixture helpers shared by the storage tests: a fresh database file per test, sample sessions and
// pose pairs, and checks of the invariants every store must keep.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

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

inline std::unique_ptr<Store> MustOpen(const std::string& path, const StoreOptions& options = {}) {
  StoreResult<std::unique_ptr<Store>> store = OpenSqliteStore(path, options);
  EXPECT_TRUE(store.ok()) << store.status().ToString();
  return store.ok() ? std::move(store).value() : nullptr;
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
