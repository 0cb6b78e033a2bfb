// The store's contract for stream sessions (issue 16): timed samples per stream, stored
// atomically, idempotent by (stream, t), a conflict for another pose at a stored time, listed
// in arrival order, read back in time order, refused for a session that takes pairs.
#include <gtest/gtest.h>

#include <limits>

#include "storage/rows.h"
#include "storage_test_support.h"

namespace handeye::storage::testing {
namespace {

NewStreamSample Sample(double t_s, int stop) {
  return {t_s, R"({"t": )" + std::to_string(t_s) + R"(, "pose": {"matrix": []}})",
          SamplePose(stop)};
}

// Every test runs on both engines (Sqlite, Postgres).
class StreamStoreTest : public ::testing::TestWithParam<Engine> {
 protected:
  void SetUp() override {
    if (database_.db.empty()) GTEST_SKIP() << database_.skip_reason;
    store_ = MustOpen(database_.db);
    ASSERT_NE(store_, nullptr);
    SessionSpec spec = SampleSpec("streams");
    spec.intake = Intake::kStream;
    StoreResult<Session> session = store_->CreateSession(spec);
    ASSERT_OK(session);
    id_ = session->id;
  }
  TestDatabase database_{GetParam()};
  std::unique_ptr<Store> store_;
  std::string id_;
};
INSTANTIATE_TEST_SUITE_P(Engines, StreamStoreTest, kEngines, EngineName());

TEST_P(StreamStoreTest, StoresBothStreamsAndReadsThemInTimeOrder) {
  // Arrival order is not time order: the read for a solve sorts by time.
  ASSERT_OK(store_->AppendStreamSamples(id_, StreamKind::kRobot,
                                        {Sample(2.0, 2), Sample(1.0, 1), Sample(3.0, 3)}));
  ASSERT_OK(store_->AppendStreamSamples(id_, StreamKind::kCamera, {Sample(1.5, 7)}));
  const Session session = store_->GetSession(id_).value();
  EXPECT_EQ(session.spec.intake, Intake::kStream);
  EXPECT_EQ(session.robot_sample_count, 3);
  EXPECT_EQ(session.camera_sample_count, 1);
  EXPECT_EQ(session.pair_count, 0);

  const SessionStreams streams = store_->GetSessionStreams(id_).value();
  ASSERT_EQ(streams.robot.size(), 3u);
  EXPECT_EQ(streams.robot[0].t_s, 1.0);
  EXPECT_EQ(streams.robot[0].index, 1);  // it arrived second
  EXPECT_EQ(streams.robot[2].t_s, 3.0);
  EXPECT_TRUE(streams.robot[1].pose.isApprox(SamplePose(2), 1e-15));
  ASSERT_EQ(streams.camera.size(), 1u);
  EXPECT_TRUE(streams.camera[0].pose.isApprox(SamplePose(7), 1e-15));
  EXPECT_EQ(streams.session.revision, session.revision);

  const Page<StreamSampleRecord> first =
      store_->ListStreamSamples(id_, StreamKind::kRobot, 2, "").value();
  ASSERT_EQ(first.items.size(), 2u);
  EXPECT_EQ(first.items[0].t_s, 2.0);  // arrival order
  ASSERT_TRUE(first.next_cursor.has_value());
  const Page<StreamSampleRecord> second =
      store_->ListStreamSamples(id_, StreamKind::kRobot, 2, *first.next_cursor).value();
  ASSERT_EQ(second.items.size(), 1u);
  EXPECT_EQ(second.items[0].t_s, 3.0);
  EXPECT_FALSE(second.next_cursor.has_value());
}

TEST_P(StreamStoreTest, ResentSamplesAreDuplicatesAndChangeNothing) {
  ASSERT_OK(store_->AppendStreamSamples(id_, StreamKind::kRobot, {Sample(1.0, 1), Sample(2.0, 2)}));
  const std::int64_t revision = store_->GetSession(id_)->revision;
  const AppendOutcome again =
      store_->AppendStreamSamples(id_, StreamKind::kRobot, {Sample(2.0, 2), Sample(2.0, 2)})
          .value();
  EXPECT_EQ(again.accepted, 0);
  EXPECT_EQ(again.duplicates, 2);
  EXPECT_EQ(again.items[0].index, 1);
  EXPECT_TRUE(again.items[1].duplicate);
  EXPECT_EQ(store_->GetSession(id_)->revision, revision);
  // The same time in the other stream is another sample.
  const AppendOutcome camera =
      store_->AppendStreamSamples(id_, StreamKind::kCamera, {Sample(2.0, 2)}).value();
  EXPECT_EQ(camera.accepted, 1);
}

TEST_P(StreamStoreTest, AnotherPoseAtAStoredTimeIsAConflictAndStoresNothing) {
  ASSERT_OK(store_->AppendStreamSamples(id_, StreamKind::kRobot, {Sample(1.0, 1)}));
  const std::int64_t revision = store_->GetSession(id_)->revision;
  const AppendOutcome stored_clash =
      store_->AppendStreamSamples(id_, StreamKind::kRobot, {Sample(5.0, 5), Sample(1.0, 9)})
          .value();
  ASSERT_TRUE(stored_clash.conflict.has_value());
  EXPECT_EQ(stored_clash.conflict->position, 1u);
  EXPECT_EQ(stored_clash.conflict->index, 0);
  EXPECT_EQ(stored_clash.conflict->client_id, "1");
  const AppendOutcome batch_clash =
      store_->AppendStreamSamples(id_, StreamKind::kRobot, {Sample(6.0, 6), Sample(6.0, 7)})
          .value();
  ASSERT_TRUE(batch_clash.conflict.has_value());
  EXPECT_EQ(batch_clash.conflict->earlier_position, 0u);
  EXPECT_EQ(store_->GetSession(id_)->robot_sample_count, 1);  // 5.0 and 6.0 not stored
  EXPECT_EQ(store_->GetSession(id_)->revision, revision);
}

TEST_P(StreamStoreTest, RefusesBadSamplesAndPairSessionsWholeBatch) {
  NewStreamSample bad_time = Sample(std::numeric_limits<double>::quiet_NaN(), 1);
  EXPECT_EQ(store_->AppendStreamSamples(id_, StreamKind::kRobot, {Sample(1.0, 1), bad_time})
                .status()
                .code(),
            StorageError::kInvalid);
  NewStreamSample not_object = Sample(2.0, 2);
  not_object.received_json = "[1]";
  EXPECT_EQ(store_->AppendStreamSamples(id_, StreamKind::kRobot, {Sample(1.0, 1), not_object})
                .status()
                .code(),
            StorageError::kInvalid);
  EXPECT_EQ(store_->GetSession(id_)->robot_sample_count, 0);

  const std::string pairs_session = store_->CreateSession(SampleSpec("pairs"))->id;
  EXPECT_EQ(store_->AppendStreamSamples(pairs_session, StreamKind::kRobot, {Sample(1.0, 1)})
                .status()
                .code(),
            StorageError::kConflict);
  EXPECT_EQ(store_->AppendStreamSamples("nosuchsession", StreamKind::kRobot, {Sample(1.0, 1)})
                .status()
                .code(),
            StorageError::kNotFound);
}

TEST_P(StreamStoreTest, SamplesSurviveReopenAndDeleteTakesThem) {
  ASSERT_OK(store_->AppendStreamSamples(id_, StreamKind::kCamera, {Sample(0.25, 3)}));
  store_.reset();
  store_ = MustOpen(database_.db);
  ASSERT_EQ(store_->GetSessionStreams(id_)->camera.size(), 1u);
  ASSERT_OK(store_->DeleteSession(id_));
  EXPECT_EQ(store_->GetSessionStreams(id_).status().code(), StorageError::kNotFound);
}

// Schema v5 added session columns; a list that reads the key after them must find it there.
TEST(SessionColumns, TheCountMatchesTheList) {
  const std::string columns = kSessionColumns;
  EXPECT_EQ(std::count(columns.begin(), columns.end(), ',') + 1, kSessionColumnCount);
}

class StreamStoreLimit : public ::testing::TestWithParam<Engine> {};
INSTANTIATE_TEST_SUITE_P(Engines, StreamStoreLimit, kEngines, EngineName());

TEST_P(StreamStoreLimit, AStreamPastItsLimitIsSessionFull) {
  const TestDatabase database(GetParam());
  if (database.db.empty()) GTEST_SKIP() << database.skip_reason;
  StoreOptions options;
  options.max_samples_per_stream = 3;
  auto store = OpenStore(database.db, options);
  ASSERT_OK(store);
  SessionSpec spec = SampleSpec("limited");
  spec.intake = Intake::kStream;
  const std::string id = (*store)->CreateSession(spec)->id;
  ASSERT_OK((*store)->AppendStreamSamples(id, StreamKind::kRobot, {Sample(1, 1), Sample(2, 2)}));
  EXPECT_EQ((*store)
                ->AppendStreamSamples(id, StreamKind::kRobot, {Sample(3, 3), Sample(4, 4)})
                .status()
                .code(),
            StorageError::kSessionFull);
  // A resent sample does not count; the other stream has its own limit.
  ASSERT_OK((*store)->AppendStreamSamples(id, StreamKind::kRobot, {Sample(2, 2), Sample(3, 3)}));
  ASSERT_OK((*store)->AppendStreamSamples(id, StreamKind::kCamera, {Sample(1, 1)}));
}

}  // namespace
}  // namespace handeye::storage::testing
