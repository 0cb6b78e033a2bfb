#include "solver/timed_pose.h"

#include <algorithm>
#include <numeric>

namespace handeye {

SortedStream SortStream(std::span<const TimedPose> stream, double reference_s) {
  std::vector<int> order(stream.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return stream[static_cast<std::size_t>(a)].t_s < stream[static_cast<std::size_t>(b)].t_s;
  });
  SortedStream sorted;
  sorted.reference_s = reference_s;
  sorted.t_s.reserve(order.size());
  sorted.poses.reserve(order.size());
  sorted.input_index.reserve(order.size());
  for (const int k : order) {
    const TimedPose& sample = stream[static_cast<std::size_t>(k)];
    // Duplicates compare equal on the sender's clock, before the reference is subtracted.
    if (!sorted.empty() &&
        sample.t_s == stream[static_cast<std::size_t>(sorted.input_index.back())].t_s) {
      continue;
    }
    sorted.t_s.push_back(sample.t_s - reference_s);
    sorted.poses.push_back(sample.pose);
    sorted.input_index.push_back(k);
  }
  return sorted;
}

}  // namespace handeye
