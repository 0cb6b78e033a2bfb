#include "server/calibration_cache.h"

namespace handeye::server {

std::string CalibrationBodyCache::Key(const std::string& session_id, const std::string& view) {
  // Session ids are base32 (storage/records.h): '/' never occurs in one, and sorts the session's
  // keys together (a Change drops them).
  return session_id + "/" + view;
}

std::size_t CalibrationBodyCache::SizeOf(const Body& body) {
  return body.text.size() + body.content_type.size() + body.etag.size();
}

CalibrationBodyCache::Ticket CalibrationBodyCache::Start() {
  const std::lock_guard lock(mutex_);
  return invalidations_;
}

std::optional<CalibrationBodyCache::Body> CalibrationBodyCache::Find(
    const std::string& session_id, const std::string& view, std::optional<std::int64_t> revision) {
  const std::lock_guard lock(mutex_);
  if (changing_.contains(session_id)) return std::nullopt;
  const Entry* entry = entries_.Find(Key(session_id, view));
  if (entry == nullptr || (revision && entry->revision != *revision)) return std::nullopt;
  return entry->body;
}

void CalibrationBodyCache::Keep(const std::string& session_id, const std::string& view,
                                Ticket ticket, std::int64_t revision, Body body) {
  if (SizeOf(body) > max_bytes_ / 16) return;
  const std::string key = Key(session_id, view);
  const std::lock_guard lock(mutex_);
  // A Change since (perhaps of this session, after its store was read: the body may be older than
  // the solve just stored), or one under way.
  if (ticket != invalidations_ || changing_.contains(session_id)) return;
  if (const Entry* kept = entries_.Find(key); kept != nullptr && kept->revision > revision) {
    return;  // a slower request rendered an older revision
  }
  const std::size_t cost = SizeOf(body);
  entries_.Put(key, {revision, std::move(body)}, cost);
}

void CalibrationBodyCache::Invalidate(const std::string& session_id, int changing) {
  const std::lock_guard lock(mutex_);
  ++invalidations_;
  if ((changing_[session_id] += changing) == 0) changing_.erase(session_id);
  entries_.ErasePrefix(Key(session_id, ""));
}

CalibrationBodyCache::Change::Change(CalibrationBodyCache& cache, std::string session_id)
    : cache_(cache), session_id_(std::move(session_id)) {
  cache_.Invalidate(session_id_, +1);
}

CalibrationBodyCache::Change::~Change() { cache_.Invalidate(session_id_, -1); }

std::size_t CalibrationBodyCache::bytes() {
  const std::lock_guard lock(mutex_);
  return entries_.cost();
}

}  // namespace handeye::server
