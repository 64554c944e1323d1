// The explorer's answers by canonical request (CanonicalRequest::key): a second identical
// request costs no construction. Thread-safe; bounded in bytes (the key's and the answer's
// strings), the least recently used entries go first.
#pragma once

#include <cstddef>
#include <list>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

#include "apps/explorer/api.h"

namespace lyapkit::explorer {

class ResponseCache {
 public:
  // Holds answers of at most `capacity_bytes` (>= 1) in all, as counted by entry_bytes.
  explicit ResponseCache(std::size_t capacity_bytes);

  std::optional<Response> find(const std::string& key);
  // Stores the answer, dropping the least recently used ones until all fit; an answer larger
  // than the capacity alone is not stored.
  void store(const std::string& key, const Response& response);

 private:
  using Entry = std::pair<std::string, Response>;
  // What one entry counts: the bytes of its key, body, content type and file name.
  static std::size_t entry_bytes(const std::string& key, const Response& response);
  void drop(std::list<Entry>::iterator it);

  std::mutex mutex_;
  std::size_t capacity_, bytes_ = 0;
  std::list<Entry> entries_;  // most recently used first
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;
};

}  // namespace lyapkit::explorer
