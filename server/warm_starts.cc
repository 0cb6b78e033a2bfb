#include "server/warm_starts.h"

namespace handeye::server {

std::optional<WarmStart> WarmStarts::Get(const std::string& session_id,
                                         const std::string& settings_key) {
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(session_id);
  if (it == entries_.end() || it->second.settings_key != settings_key) return std::nullopt;
  return it->second.start;
}

void WarmStarts::Put(const std::string& session_id, const std::string& settings_key,
                     const WarmStart& start) {
  if (capacity_ == 0) return;
  std::lock_guard lock(mutex_);
  auto [it, inserted] = entries_.try_emplace(session_id);
  if (inserted) {
    recency_.push_front(session_id);
    it->second.recency = recency_.begin();
  } else {
    recency_.splice(recency_.begin(), recency_, it->second.recency);
  }
  it->second.settings_key = settings_key;
  it->second.start = start;
  while (entries_.size() > capacity_) {
    entries_.erase(recency_.back());
    recency_.pop_back();
  }
}

void WarmStarts::Forget(const std::string& session_id) {
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(session_id);
  if (it == entries_.end()) return;
  recency_.erase(it->second.recency);
  entries_.erase(it);
}

std::size_t WarmStarts::size() {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

}  // namespace handeye::server
