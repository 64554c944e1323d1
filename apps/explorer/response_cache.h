// The explorer's answers by canonical request (CanonicalRequest::key): a second identical
// request costs no construction. Thread-safe; the least recently used entry goes first.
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
  // Holds at most `capacity` answers (>= 1).
  explicit ResponseCache(std::size_t capacity);

  std::optional<Response> find(const std::string& key);
  void store(const std::string& key, const Response& response);
  std::size_t size() const;

 private:
  using Entry = std::pair<std::string, Response>;
  mutable std::mutex mutex_;
  std::size_t capacity_;
  std::list<Entry> entries_;  // most recently used first
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;
};

}  // namespace lyapkit::explorer
