#include "apps/explorer/response_cache.h"

#include "lib/error.h"

namespace lyapkit::explorer {

ResponseCache::ResponseCache(std::size_t capacity_bytes) : capacity_(capacity_bytes) {
  LYAPKIT_ASSERT(capacity_bytes >= 1);
}

std::size_t ResponseCache::entry_bytes(const std::string& key, const Response& response) {
  return key.size() + response.body.size() + response.content_type.size() +
         response.filename.size();
}

std::optional<Response> ResponseCache::find(const std::string& key) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = index_.find(key);
  if (it == index_.end()) return std::nullopt;
  entries_.splice(entries_.begin(), entries_, it->second);
  return it->second->second;
}

void ResponseCache::drop(std::list<Entry>::iterator it) {
  bytes_ -= entry_bytes(it->first, it->second);
  index_.erase(it->first);
  entries_.erase(it);
}

void ResponseCache::store(const std::string& key, const Response& response) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (const auto it = index_.find(key); it != index_.end()) drop(it->second);
  const std::size_t size = entry_bytes(key, response);
  if (size > capacity_) return;
  while (bytes_ + size > capacity_) drop(std::prev(entries_.end()));
  entries_.emplace_front(key, response);
  index_[key] = entries_.begin();
  bytes_ += size;
}

}  // namespace lyapkit::explorer
