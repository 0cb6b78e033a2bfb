// The /metrics gauges computed from the store at scrape time: sessions by state (from the session
// rows alone), and the sessions whose camera drifted (a status only for the sessions holding a
// verification: a scrape must not recompute every session's status at plant scale).
#include <array>
#include <set>
#include <string>
#include <vector>

#include "server/handlers.h"

namespace handeye::server {

namespace {

// handeye_sessions{state="..."} for every state.
std::string SessionsByState(const std::vector<storage::Session>& sessions) {
  constexpr std::size_t kStates =
      static_cast<std::size_t>(storage::SessionState::kInconsistent) + 1;
  std::array<std::int64_t, kStates> by_state{};
  for (const storage::Session& session : sessions) {
    ++by_state.at(static_cast<std::size_t>(session.state));
  }
  std::string out = "# HELP handeye_sessions Sessions by state.\n# TYPE handeye_sessions gauge\n";
  for (std::size_t i = 0; i < kStates; ++i) {
    out += "handeye_sessions{state=\"";
    out += storage::SessionStateName(static_cast<storage::SessionState>(i));
    out += "\"} " + std::to_string(by_state[i]) + "\n";
  }
  return out;
}

// handeye_session_drifted{session="ID"} 1 for every session whose drift state is "drifted".
std::string DriftedSessions(DaemonContext& ctx, const std::vector<storage::Session>& sessions) {
  std::string out =
      "# HELP handeye_session_drifted Sessions whose camera no longer agrees with X (drift "
      "state drifted).\n# TYPE handeye_session_drifted gauge\n";
  auto candidates = ctx.store->SessionsWithVerifications();
  if (!candidates) return out;
  const std::set<std::string> verified(candidates->begin(), candidates->end());
  for (const storage::Session& session : sessions) {
    if (!verified.contains(session.id)) continue;
    auto status = ctx.status_cache.Get(*ctx.store, session);
    if (status && status->drift.state == DriftState::kDrifted) {
      out += "handeye_session_drifted{session=\"" + session.id + "\"} 1\n";
    }
  }
  return out;
}

}  // namespace

std::string SessionGaugesMetrics(DaemonContext& ctx) {
  // The session rows, read once for both gauges.
  std::vector<storage::Session> sessions;
  const storage::Status listed =
      storage::ForEachSession(*ctx.store, [&](const storage::Session& s) {
        sessions.push_back(s);
        return true;
      });
  if (!listed.ok()) return "";  // no gauges rather than undercounted ones
  return SessionsByState(sessions) + DriftedSessions(ctx, sessions);
}

}  // namespace handeye::server
