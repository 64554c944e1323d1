// The server's worker pool with a gate in front of cpp-httplib (issue 22). cpp-httplib 0.11
// waits for each byte of a request head anew (its read timeout is per read, so a client that
// trickles bytes holds a worker thread for ever) and reads a request or header line into memory
// without a length bound. A connection reaches cpp-httplib only once its head (through the blank
// line) has arrived whole, or its peer stopped sending, within kHeadSeconds of a worker taking
// it and in at most kMaxHeadBytes; otherwise it is reset unread. The server lets a connection
// carry one request, so that every request passes the gate.
#pragma once

#include <httplib.h>
#include <sys/types.h>

#include <cstddef>
#include <functional>
#include <mutex>
#include <set>

namespace lyapkit::explorer {

inline constexpr double kHeadSeconds = 1;
inline constexpr std::size_t kMaxHeadBytes = 64 * 1024;

class GatedThreadPool : public httplib::TaskQueue {
 public:
  // `threads` workers for the connections accepted on `port` (read when the first connection
  // comes: the bound port).
  GatedThreadPool(std::size_t threads, const int& port);

  // Called by cpp-httplib's accept loop right after it accepted a connection; `fn` serves it.
  void enqueue(std::function<void()> fn) override;
  void shutdown() override;

 private:
  // The socket accept() just returned: the one connection to `port_` not yet claimed, now
  // claimed (its inode); -1 when there is none (the peer already reset it).
  int claim_accepted(ino_t& inode);

  httplib::ThreadPool pool_;
  const int& port_;
  std::mutex mutex_;
  std::set<ino_t> claimed_;  // the connections enqueued and not yet served
};

}  // namespace lyapkit::explorer
