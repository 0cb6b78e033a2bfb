#include "server/warm_starts.h"

namespace handeye::server {

std::optional<WarmStart> WarmStarts::Get(const std::string& session_id,
                                         const std::string& settings_key) {
  const std::lock_guard lock(mutex_);
  const Entry* entry = entries_.Find(session_id);
  if (entry == nullptr || entry->settings_key != settings_key) return std::nullopt;
  return entry->start;
}

void WarmStarts::Put(const std::string& session_id, const std::string& settings_key,
                     const WarmStart& start) {
  const std::lock_guard lock(mutex_);
  entries_.Put(session_id, {settings_key, start});
}

void WarmStarts::Forget(const std::string& session_id) {
  const std::lock_guard lock(mutex_);
  entries_.Erase(session_id);
}

std::size_t WarmStarts::size() {
  const std::lock_guard lock(mutex_);
  return entries_.size();
}

}  // namespace handeye::server
