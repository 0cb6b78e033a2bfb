#include "solver/motions.h"

#include <cassert>

namespace handeye {

namespace {

Motion MakeMotion(const PosePair& first, const PosePair& second, int i, int j,
                  Configuration configuration) {
  const Pose& G_i = first.T_base_flange;
  const Pose& G_j = second.T_base_flange;
  Motion m;
  m.i = i;
  m.j = j;
  m.A = configuration == Configuration::kEyeInHand ? Pose(G_i.inverse() * G_j)
                                                   : Pose(G_i * G_j.inverse());
  m.B = first.T_cam_target * second.T_cam_target.inverse();
  return m;
}

}  // namespace

std::vector<Motion> FormMotions(std::span<const PosePair> pairs, Configuration configuration,
                                Pairing pairing) {
  std::vector<Motion> motions;
  motions.reserve(MotionCount(pairs.size(), pairing));
  const int n = static_cast<int>(pairs.size());
  for (int i = 0; i < n; ++i) {
    const int last = pairing == Pairing::kAll ? n : std::min(n, i + 2);
    for (int j = i + 1; j < last; ++j) {
      motions.push_back(MakeMotion(pairs[i], pairs[j], i, j, configuration));
    }
  }
  return motions;
}

std::vector<Motion> FormMotions(std::span<const PosePair> pairs, Configuration configuration,
                                std::span<const StopPair> stop_pairs) {
  std::vector<Motion> motions;
  motions.reserve(stop_pairs.size());
  for (const StopPair& p : stop_pairs) {
    assert(0 <= p.i && p.i < p.j && p.j < static_cast<int>(pairs.size()) &&
           "stop pair out of order");
    motions.push_back(MakeMotion(pairs[static_cast<std::size_t>(p.i)],
                                 pairs[static_cast<std::size_t>(p.j)], p.i, p.j, configuration));
  }
  return motions;
}

Pose ConstantTransformFor(const PosePair& pair, const Pose& X, Configuration configuration) {
  const Pose& G = pair.T_base_flange;
  return configuration == Configuration::kEyeInHand ? Pose(G * X * pair.T_cam_target)
                                                    : Pose(G.inverse() * X * pair.T_cam_target);
}

std::size_t MotionCount(std::size_t stops, Pairing pairing) {
  if (stops < 2) return 0;
  return pairing == Pairing::kAll ? stops * (stops - 1) / 2 : stops - 1;
}

}  // namespace handeye
