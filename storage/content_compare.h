// What both engines decide alike, so that their answers and messages agree: how a resent pair or
// sample is told from a different one (store.h AppendPairs and AppendStreamSamples), the checks of
// a stream batch before anything is written, and new session ids. Internal.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "storage/records.h"
#include "storage/status.h"

namespace handeye::storage {

// The largest entry-by-entry difference of two poses (NaN when either has a NaN).
double LargestDifference(const Pose& a, const Pose& b);
// Within kSamePoseTolerance entry by entry; false for NaN.
bool SamePose(const Pose& a, const Pose& b);
// "" when a new pair (robot_a, camera_a) has the same content as a stored or earlier one
// (robot_b, camera_b, excluded or not), else how they differ, for a person.
std::string ContentDifference(const Pose& robot_a, const Pose& camera_a, const Pose& robot_b,
                              const Pose& camera_b, bool b_excluded);
// A sample's time as the API wrote it: shortest round-trip text, so a conflict names it exactly.
std::string TimeText(double t_s);

// A stored pair that a batch's client id names.
struct StoredPair {
  std::int64_t index = 0;
  Pose robot;
  Pose camera;
  bool excluded = false;
};

// What a pair of a batch repeats: a stored pair (its index), an earlier pair of the batch (its
// position), or nothing; or the conflict when its id is taken by different content.
struct Repeat {
  std::int64_t stored_index = -1;
  std::optional<std::size_t> earlier_position;
  std::optional<PairConflict> conflict;
};

// What each pair of a batch repeats (AppendPairs' first pass, before anything is written);
// `stored` finds the session's pair holding a client id, if any. Stops at the first conflict.
std::vector<Repeat> FindRepeats(
    const std::vector<NewPair>& pairs,
    const std::function<std::optional<StoredPair>(const std::string& client_id)>& stored);

// The checks of AppendStreamSamples before anything is written: kConflict for a session that
// takes pairs, kInvalid naming the sample for a non-finite time or pose.
Status CheckStreamBatch(const std::string& session_id, Intake intake,
                        const std::vector<NewStreamSample>& samples);

// 16 characters of lower-case RFC 4648 base32: 80 random bits, URL-safe.
std::string NewSessionId();

}  // namespace handeye::storage
