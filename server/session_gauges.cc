// The /metrics gauges computed from the stored sessions at scrape time, in one pass over them:
// sessions by state, and the sessions whose camera drifted.
#include <array>

#include "server/handlers.h"

namespace handeye::server {

std::string SessionGaugesMetrics(DaemonContext& ctx) {
  constexpr std::size_t kStates =
      static_cast<std::size_t>(storage::SessionState::kInconsistent) + 1;
  std::array<std::int64_t, kStates> by_state{};
  std::string drifted;
  std::string cursor;
  for (;;) {
    auto page = ctx.store->ListSessions(storage::kMaxPageSize, cursor);
    if (!page) return "";  // no gauges rather than undercounted ones
    for (const storage::Session& session : page->items) {
      ++by_state.at(static_cast<std::size_t>(session.state));
      auto status = ctx.status_cache.Get(*ctx.store, session);
      if (status && status->drift.state == DriftState::kDrifted) {
        drifted += "handeye_session_drifted{session=\"" + session.id + "\"} 1\n";
      }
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
  return out +
         "# HELP handeye_session_drifted Sessions whose camera no longer agrees with X (drift "
         "state drifted).\n# TYPE handeye_session_drifted gauge\n" +
         drifted;
}

}  // namespace handeye::server
