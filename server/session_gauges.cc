// The /metrics gauges computed from the store at scrape time: sessions by state (from the session
// rows alone), and the sessions whose camera drifted (a status only for the sessions holding a
// verification: a scrape must not recompute every session's status at plant scale).
#include <array>

#include "server/handlers.h"

namespace handeye::server {

namespace {

// handeye_sessions{state="..."} for every state, or "" when the store does not answer.
std::string SessionsByState(storage::Store& store) {
  constexpr std::size_t kStates =
      static_cast<std::size_t>(storage::SessionState::kInconsistent) + 1;
  std::array<std::int64_t, kStates> by_state{};
  std::string cursor;
  for (;;) {
    auto page = store.ListSessions(storage::kMaxPageSize, cursor);
    if (!page) return "";  // no gauge rather than an undercounted one
    for (const storage::Session& session : page->items) {
      ++by_state.at(static_cast<std::size_t>(session.state));
    }
    if (!page->next_cursor) break;
    cursor = *page->next_cursor;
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
std::string DriftedSessions(DaemonContext& ctx) {
  std::string out =
      "# HELP handeye_session_drifted Sessions whose camera no longer agrees with X (drift "
      "state drifted).\n# TYPE handeye_session_drifted gauge\n";
  auto candidates = ctx.store->SessionsWithVerifications();
  if (!candidates) return out;
  for (const std::string& id : *candidates) {
    auto session = ctx.store->GetSession(id);
    if (!session) continue;  // deleted since
    auto status = ctx.status_cache.Get(*ctx.store, *session);
    if (status && status->drift.state == DriftState::kDrifted) {
      out += "handeye_session_drifted{session=\"" + id + "\"} 1\n";
    }
  }
  return out;
}

}  // namespace

std::string SessionGaugesMetrics(DaemonContext& ctx) {
  return SessionsByState(*ctx.store) + DriftedSessions(ctx);
}

}  // namespace handeye::server
