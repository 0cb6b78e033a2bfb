// Time-stamped poses of a stream (issue 16): the robot's T_base_flange at 100–500 Hz, the camera's
// T_cam_target at 10–30 Hz, each on its sender's clock.
#pragma once

#include <span>
#include <vector>

#include "solver/geometry.h"

namespace handeye {

struct TimedPose {
  double t_s = 0.0;  // seconds on the sender's clock (may be epoch seconds, e.g. 1487321563.68)
  Pose pose = Pose::Identity();
};

// A stream in time order with its times relative to `reference_s`: epoch seconds keep only ~0.2 µs
// of precision, their differences keep it all.
struct SortedStream {
  double reference_s = 0.0;
  std::vector<double> t_s;       // relative to reference_s, strictly increasing
  std::vector<Pose> poses;       // same order
  std::vector<int> input_index;  // position of each sample in the span given to SortStream
  std::size_t size() const { return t_s.size(); }
  bool empty() const { return t_s.empty(); }
};

// Sorts by time (stable); of samples with the same time the first given is kept.
SortedStream SortStream(std::span<const TimedPose> stream, double reference_s);

}  // namespace handeye
