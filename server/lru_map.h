// A map bounded by a budget, the least recently used entry dropped first: the daemon's in-memory
// caches (status, warm starts, calibration bodies) keep what is asked for often and cannot grow
// without bound. Each entry costs what its owner says (1 for a count bound, its bytes for a size
// bound); a budget of 0 keeps nothing. Keys are ordered, so a prefix of them can be dropped at
// once. Not thread-safe: the owning cache holds its own lock around it.
#pragma once

#include <cstddef>
#include <list>
#include <map>
#include <string>
#include <utility>

namespace handeye::server {

template <typename Value>
class LruMap {
 public:
  explicit LruMap(std::size_t budget) : budget_(budget) {}

  // The entry for `key`, now the most recently used; nullptr if there is none.
  Value* Find(const std::string& key) {
    const auto it = entries_.find(key);
    if (it == entries_.end()) return nullptr;
    recency_.splice(recency_.begin(), recency_, it->second.recency);
    return &it->second.value;
  }

  // Keeps `value` for `key` (replacing what it had), the most recently used, then drops the least
  // recently used entries while the costs exceed the budget. A value costing more than the whole
  // budget is not kept (and drops nothing else); the key's old value goes.
  void Put(const std::string& key, Value value, std::size_t cost = 1) {
    if (cost > budget_) return Erase(key);
    auto [it, inserted] = entries_.try_emplace(key);
    if (inserted) {
      recency_.push_front(key);
      it->second.recency = recency_.begin();
    } else {
      recency_.splice(recency_.begin(), recency_, it->second.recency);
      cost_ -= it->second.cost;
    }
    it->second.value = std::move(value);
    it->second.cost = cost;
    cost_ += cost;
    while (cost_ > budget_ && !entries_.empty()) Drop(entries_.find(recency_.back()));
  }

  void Erase(const std::string& key) {
    const auto it = entries_.find(key);
    if (it != entries_.end()) Drop(it);
  }

  // Drops every entry whose key starts with `prefix`.
  void ErasePrefix(const std::string& prefix) {
    auto it = entries_.lower_bound(prefix);
    while (it != entries_.end() && it->first.starts_with(prefix)) Drop(it++);
  }

  std::size_t size() const { return entries_.size(); }
  std::size_t cost() const { return cost_; }

 private:
  struct Entry {
    Value value;
    std::size_t cost = 0;
    std::list<std::string>::iterator recency;  // its place in recency_
  };
  using Entries = std::map<std::string, Entry>;

  void Drop(typename Entries::iterator it) {
    cost_ -= it->second.cost;
    recency_.erase(it->second.recency);
    entries_.erase(it);
  }

  const std::size_t budget_;
  Entries entries_;
  std::list<std::string> recency_;  // keys, most recently used first
  std::size_t cost_ = 0;
};

}  // namespace handeye::server
