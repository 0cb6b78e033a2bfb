#include "storage/content_compare.h"

#include <cmath>
#include <random>
#include <sstream>
#include <string_view>
#include <unordered_map>

namespace handeye::storage {

double LargestDifference(const Pose& a, const Pose& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

bool SamePose(const Pose& a, const Pose& b) {
  return LargestDifference(a, b) <= kSamePoseTolerance;  // false for NaN
}

std::string ContentDifference(const Pose& robot_a, const Pose& camera_a, const Pose& robot_b,
                              const Pose& camera_b, bool b_excluded) {
  const double robot = LargestDifference(robot_a, robot_b);
  const double camera = LargestDifference(camera_a, camera_b);
  // Written so that a NaN difference counts as different.
  if (!(robot <= kSamePoseTolerance) || !(camera <= kSamePoseTolerance)) {
    return "a different pose (robot matrices differ by up to " + std::to_string(robot) +
           ", camera matrices by up to " + std::to_string(camera) + ")";
  }
  if (b_excluded) return "the same poses, but the stored pair is excluded";
  return "";
}

std::string TimeText(double t_s) {
  std::ostringstream text;
  text.precision(17);
  text << t_s;
  return text.str();
}

std::vector<Repeat> FindRepeats(
    const std::vector<NewPair>& pairs,
    const std::function<std::optional<StoredPair>(const std::string& client_id)>& stored) {
  std::vector<Repeat> repeats(pairs.size());
  std::unordered_map<std::string_view, std::size_t> first;  // client id -> first position
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const NewPair& pair = pairs[i];
    if (!pair.client_id) continue;
    Repeat& repeat = repeats[i];
    if (auto seen = first.find(*pair.client_id); seen != first.end()) {
      const NewPair& earlier = pairs[seen->second];
      const std::string difference =
          ContentDifference(pair.T_base_flange, pair.T_cam_target, earlier.T_base_flange,
                            earlier.T_cam_target, /*b_excluded=*/false);
      if (!difference.empty()) {
        repeat.conflict = PairConflict{i, *pair.client_id, -1, seen->second,
                                       "pair " + std::to_string(seen->second) +
                                           " of the batch has this id with " + difference};
        return repeats;
      }
      repeat.earlier_position = seen->second;
      continue;
    }
    first.emplace(*pair.client_id, i);
    const std::optional<StoredPair> match = stored(*pair.client_id);
    if (!match) continue;
    const std::string difference = ContentDifference(pair.T_base_flange, pair.T_cam_target,
                                                     match->robot, match->camera, match->excluded);
    if (!difference.empty()) {
      repeat.conflict = PairConflict{
          i, *pair.client_id, match->index, 0,
          "stored pair " + std::to_string(match->index) + " has this id with " + difference};
      return repeats;
    }
    repeat.stored_index = match->index;
  }
  return repeats;
}

Status CheckStreamBatch(const std::string& session_id, Intake intake,
                        const std::vector<NewStreamSample>& samples) {
  if (intake != Intake::kStream) {
    return Status::Conflict("session '" + session_id +
                            "' takes pose pairs, not streams (create it with "
                            "\"pairing\": \"stream\")");
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::string where = "sample " + std::to_string(i) + " of the batch";
    if (!std::isfinite(samples[i].t_s)) return Status::Invalid(where + ": non-finite time");
    if (!samples[i].pose.matrix().allFinite()) {
      return Status::Invalid(where + ": pose has a non-finite entry");
    }
  }
  return Status::Ok();
}

std::string NewSessionId() {
  static constexpr char kAlphabet[] = "abcdefghijklmnopqrstuvwxyz234567";
  std::random_device random;
  std::string id(16, 'a');
  for (char& c : id) c = kAlphabet[random() % 32];
  return id;
}

}  // namespace handeye::storage
